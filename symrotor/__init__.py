"""symrotor: helicopter main-rotor aeroelasticity and cabin vibration.

The package is layered by physical concept:

* :mod:`symrotor.conventions` -- frames, signs and the unit policy (read first);
* :mod:`symrotor.shapes`, :mod:`symrotor.quadrature` -- numeric shape functions and span
  integration;
* :mod:`symrotor.kinematics` -- symbolic section kinematics of the deformed blade;
* :mod:`symrotor.blade` -- the symbolic flap-lag-torsion blade model (CasADi Functions);
* :mod:`symrotor.rotordata` -- rotor input files and their validation;
* :mod:`symrotor.modes` -- rotating natural frequencies and fan diagrams;
* :mod:`symrotor.cli` -- the ``symrotor`` command.
"""

__version__ = "0.1.0"
