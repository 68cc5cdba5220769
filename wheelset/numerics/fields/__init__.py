"""Fields and flows: a smooth ODE with exact symbolic derivatives (``field``), its code written as LLVM IR and
compiled part by part when first asked for (``llvm_ir``, ``native``, ``codegen``, ``compiled_field``), the
disk cache (``cache``), the DOP853 integrator with variational equations compiled once per machine
(``integrator``, ``dop853``), the flow it gives (``flow``), derivative tensors (``tensors``) and systems with
exact answers (``examples``).

Group 2 of the generic layer's 7: it may import from ``core`` (``tests/test_layers.py`` checks that imports run
only downward).
"""
