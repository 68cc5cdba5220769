"""Machine code from LLVM IR in this process (``compile_ir``), and calls to it from numba (``call_native``).

A field's functions are straight-line arithmetic (``llvm_ir``): LLVM compiles them in milliseconds, where numba's
pipeline takes about a second per function.  ``compile_ir`` optimises a module and adds it to one MCJIT engine
for the process, for the CPU numba compiles for (``NUMBA_CPU_NAME`` and ``NUMBA_CPU_FEATURES`` are honoured
alike); the functions are then known by their addresses, which stay valid for the life of the process (and of
processes forked from it).

``call_native(address, a, b, …)``, inside numba code, calls the function at ``address`` with the data pointers
of the C-contiguous float64 arrays ``a, b, …`` (``void f(double*, double*, …)``).  The caller holds no address
of a Python object, so numba caches it on disk like any other function: the integrator is compiled once per
machine and calls every field through addresses it is given.
"""
from __future__ import annotations

import platform

from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

OPTIMISATION_LEVEL = 3

_engine = None
_target_machine = None


def _machine():
    """The process's target machine and MCJIT engine, made at first use."""
    global _engine, _target_machine
    if _engine is None:
        import llvmlite.binding as llvm
        from numba.core import config
        from numba.core.codegen import get_host_cpu_features

        llvm.initialize_native_target()
        llvm.initialize_native_asmprinter()
        cpu = config.CPU_NAME or llvm.get_host_cpu_name()
        features = config.CPU_FEATURES if config.CPU_FEATURES is not None else get_host_cpu_features()
        x86 = platform.machine().lower() in ("x86_64", "amd64", "i386", "i686")
        _target_machine = llvm.Target.from_default_triple().create_target_machine(
            cpu=cpu, features=features, opt=OPTIMISATION_LEVEL, reloc="static" if x86 else "default",
            codemodel="jitdefault", jit=True)
        _engine = llvm.create_mcjit_compiler(llvm.parse_assembly(""), _target_machine)
    return _engine, _target_machine


def compile_ir(text: str, names) -> dict[str, int]:
    """Compile the LLVM module ``text`` and return the addresses of its functions ``names``."""
    import llvmlite.binding as llvm

    engine, machine = _machine()
    module = llvm.parse_assembly(text)
    module.triple = machine.triple
    module.data_layout = str(machine.target_data)
    module.verify()
    builder = llvm.create_pass_builder(machine, llvm.create_pipeline_tuning_options(OPTIMISATION_LEVEL))
    builder.getModulePassManager().run(module, builder)
    engine.add_module(module)
    engine.finalize_object()
    return {name: engine.get_function_address(name) for name in names}


def _float_vector(t) -> bool:
    return isinstance(t, types.Array) and t.ndim == 1 and t.layout == "C" and t.dtype == types.float64


@intrinsic
def call_native(typingctx, address, *arrays):
    """``call_native(address, a, b, …)``: call ``void f(double* a, double* b, …)`` at ``address``."""
    if len(arrays) == 1 and isinstance(arrays[0], types.BaseTuple):
        arrays = tuple(arrays[0])
    if not isinstance(address, types.Integer) or not all(_float_vector(a) for a in arrays):
        return None
    signature = types.void(address, types.BaseTuple.from_types(arrays))

    def codegen(context, builder, sig, args):
        pointers = [cgutils.create_struct_proxy(t)(context, builder, value=builder.extract_value(args[1], i)).data
                    for i, t in enumerate(sig.args[1])]
        function_type = ir.FunctionType(ir.VoidType(), [p.type for p in pointers])
        builder.call(builder.inttoptr(args[0], function_type.as_pointer()), pointers)
        return context.get_dummy_value()
    return signature, codegen
