"""symrotor: helicopter main-rotor aeroelasticity and cabin vibration.

The modules, layer by layer (a module imports only from its own layer and those above):

Foundations
    :mod:`~symrotor.conventions` (frames, signs and the unit policy: read first),
    :mod:`~symrotor.errors`, :mod:`~symrotor.validation` (input schemas),
    :mod:`~symrotor.interrupts` (Ctrl-C and SIGTERM), :mod:`~symrotor.io` (atomic files,
    output checks, progress), :mod:`~symrotor.codegen` (compiled code cache).
Blade sections
    :mod:`~symrotor.shapes` (Ritz functions), :mod:`~symrotor.quadrature` (span
    integration), :mod:`~symrotor.discretisation` (what a blade model is built for),
    :mod:`~symrotor.parameters` (the blade parameter vector), :mod:`~symrotor.kinematics`
    (symbolic section kinematics), :mod:`~symrotor.aero` (Greenberg strip aerodynamics).
Blade model
    :mod:`~symrotor.blade_functions` (the registry of named Functions every blade model
    provides), :mod:`~symrotor.blade` (the symbolic Hodges-Ormiston model),
    :mod:`~symrotor.lean` (the ordered equations with precomputed span integrals),
    :mod:`~symrotor.models` (``build_blade_model``, the factory the solvers call).
Rotor and flight
    :mod:`~symrotor.rotordata` (rotor files), :mod:`~symrotor.gust` (air velocity at the
    hub, gusts), :mod:`~symrotor.inflow` (momentum theory and its solves),
    :mod:`~symrotor.targets` (trim targets), :mod:`~symrotor.cases` (flight cases, pitch law),
    :mod:`~symrotor.state` (saved periodic states), :mod:`~symrotor.harmonics` (Fourier
    conventions and collocation operators), :mod:`~symrotor.hubloads` (root loads to
    fixed-frame hub loads, eq. 2).
Analyses
    :mod:`~symrotor.modes` (rotating modes, fan diagrams), :mod:`~symrotor.response`
    (periodic response), :mod:`~symrotor.trim` (periodic trim), :mod:`~symrotor.stability`
    (Floquet), :mod:`~symrotor.newmark`, :mod:`~symrotor.stepblocks` (step loops in generated
    code), :mod:`~symrotor.newmark_block`, :mod:`~symrotor.radau` and :mod:`~symrotor.march` (time marching),
    :mod:`~symrotor.simulation` (where a march starts).
Fuselage and cabin
    :mod:`symrotor.fe` (:mod:`~symrotor.fe.beam`, :mod:`~symrotor.fe.truss`,
    :mod:`~symrotor.fe.model`, :mod:`~symrotor.fe.assembly`, :mod:`~symrotor.fe.modal`,
    :mod:`~symrotor.fe.frf`, :mod:`~symrotor.fe.analysis`, :mod:`~symrotor.fe.nastran`),
    :mod:`~symrotor.cabin` (hub loads through the accelerance, eq. 4),
    :mod:`~symrotor.comfort` (ISO 2631-1 weightings and comfort), :mod:`~symrotor.vibration`
    (seat vibration from hub loads, and its comfort).
Application
    :mod:`~symrotor.simio` (march files), :mod:`~symrotor.cabin_vibration` (the cabin
    vibration of a case or a march: the drivers of ``symrotor vibration``),
    :mod:`~symrotor.sweep` (sweep files), :mod:`~symrotor.sweeprun` (running a sweep in
    local processes, resumable) and :mod:`~symrotor.sweepdask` (on a Dask cluster),
    :mod:`~symrotor.plotting`, :mod:`symrotor.cli`
    (the ``symrotor`` command: a harness and one module per command), :mod:`~symrotor.entry`
    (its entry point: quiet signals while the command line loads).
"""

__version__ = "0.1.0"
