"""Named rotors and propellers, built lazily from the physics packages.

* :mod:`~coaxrotor.cases.harrington`: Harrington's coaxial rotors 1 and 2 (NACA TN 2318), their
  measurements (CSV files in :mod:`coaxrotor.data`) and the two model fidelities;
* :mod:`~coaxrotor.cases.mtr`: the paper's MTR coaxial proprotor and the parameters chosen for it;
* :mod:`~coaxrotor.cases.propellers`: the built-in propellers of the validation (APC 10x7 SF,
  APC 4.2x4, NACA Report 658).

Importing a module here computes nothing: each case is built when first asked for and memoised.
This package imports none of its modules, so ``import coaxrotor.cases.harrington`` loads only what
that module needs.
"""
