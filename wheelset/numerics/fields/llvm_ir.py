"""LLVM IR for sympy expressions: a straight-line function ``out[k] = e_k(x, p, …)`` (``function_ir``).

A generated function takes one ``double*`` per input vector (``x``, ``p``, ``u``, …) and one for its output, and
evaluates the expressions once each: every distinct subexpression (sympy's structural equality) is computed once
and reused, and LLVM's optimiser removes whatever else repeats.  The arithmetic is IEEE double without fast-math
(no reassociation, no fused multiply–add), as numba compiles Python floats.

The operations: ``+ − × ÷``; integer powers by repeated squaring (``x**-k`` as ``1/x**k``); ``√`` for the
exponent ½; ``pow`` otherwise; the functions of ``FUNCTIONS``.  Anything else (a symbol not declared as an
input, an undefined function, a complex or infinite number, a relation) raises ``ValueError`` naming it.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass

import sympy as sp

FUNCTIONS = {sp.exp: "llvm.exp.f64", sp.log: "llvm.log.f64", sp.sin: "llvm.sin.f64", sp.cos: "llvm.cos.f64",
             sp.tan: "tan", sp.tanh: "tanh", sp.sinh: "sinh", sp.cosh: "cosh", sp.asin: "asin", sp.acos: "acos",
             sp.atan: "atan", sp.asinh: "asinh", sp.acosh: "acosh", sp.atanh: "atanh", sp.erf: "erf",
             sp.atan2: "atan2"}
"""The sympy functions compiled, and the LLVM intrinsic or C library function that evaluates each."""
FUNCTIONS_BY_NAME = {f.__name__: f for f in FUNCTIONS}


def check_compilable(expressions, what: str = "expression") -> None:
    """Raise ``ValueError`` naming the first part of ``expressions`` that ``function_ir`` cannot compile."""
    for expression in expressions:
        for node in sp.preorder_traversal(sp.sympify(expression)):
            if isinstance(node, sp.Function) and type(node) not in FUNCTIONS:
                raise ValueError(f"the {what} {expression} contains {node}: {type(node).__name__} is not among the "
                                 f"functions the compiler knows ({', '.join(sorted(FUNCTIONS_BY_NAME))})")
            if node.is_Atom and not node.is_Symbol and not (node.is_real and node.is_finite):
                raise ValueError(f"the {what} {expression} contains {node}, which is not a finite real number")
            if node.is_Relational or isinstance(node, (sp.logic.boolalg.BooleanFunction,
                                                      sp.logic.boolalg.BooleanAtom)):
                raise ValueError(f"the {what} {expression} contains the condition {node}; a vector field is a "
                                 "real function")


def double(value) -> str:
    """An exact LLVM constant for a float: its bits in hexadecimal."""
    return "0x%016X" % struct.unpack("<Q", struct.pack("<d", float(value)))[0]


@dataclass(frozen=True)
class FunctionIR:
    """The text of one generated function and the external functions it calls."""

    name: str
    text: str
    declarations: frozenset[str]


def module_ir(functions) -> str:
    """An LLVM module holding ``functions`` (``FunctionIR``), each external function declared once."""
    declarations = sorted(set().union(*(f.declarations for f in functions)))
    return "\n".join(declarations) + "\n\n" + "\n\n".join(f.text for f in functions) + "\n"


def function_ir(name: str, inputs, outputs) -> FunctionIR:
    """``void name(double* a, double* b, …, double* out)`` writing ``outputs[k]`` into ``out[k]``.

    ``inputs`` is a sequence of ``(argument name, symbols)``: symbol ``i`` of an argument is its entry ``i``.
    """
    emitter = _Emitter()
    head = []
    for argument, symbols in inputs:
        for i, symbol in enumerate(symbols):
            head += [f"  %{argument}.a{i} = getelementptr inbounds double, ptr %{argument}, i64 {i}",
                     f"  %{argument}.{i} = load double, ptr %{argument}.a{i}, align 8"]
            emitter.values[symbol] = f"%{argument}.{i}"
    for k, expression in enumerate(outputs):
        value = emitter.emit(sp.sympify(expression))
        emitter.lines += [f"  %out.a{k} = getelementptr inbounds double, ptr %out, i64 {k}",
                          f"  store double {value}, ptr %out.a{k}, align 8"]
    arguments = ", ".join(f"ptr noalias nocapture readonly %{argument}" for argument, _ in inputs)
    text = "\n".join([f"define void @{name}({arguments}, ptr noalias nocapture writeonly %out) nounwind {{",
                      "entry:", *head, *emitter.lines, "  ret void", "}"])
    return FunctionIR(name, text, frozenset(emitter.declarations))


class _Emitter:
    """Instructions for expressions, each distinct subexpression once (``values`` maps it to its register)."""

    def __init__(self):
        self.values: dict = {}
        self.lines: list[str] = []
        self.declarations: set[str] = set()
        self._count = 0

    def emit(self, expression) -> str:
        """The register (or constant) holding ``expression``, emitting what it needs."""
        if expression not in self.values:
            self.values[expression] = self._emit(expression)
        return self.values[expression]

    def _instruction(self, text: str) -> str:
        self._count += 1
        register = f"%t{self._count}"
        self.lines.append(f"  {register} = {text}")
        return register

    def _binary(self, operation: str, a: str, b: str) -> str:
        return self._instruction(f"{operation} double {a}, {b}")

    def _call(self, function: str, *arguments: str) -> str:
        types = ", ".join("double" for _ in arguments)
        self.declarations.add(f"declare double @{function}({types})")
        return self._instruction(f"call double @{function}({', '.join(f'double {a}' for a in arguments)})")

    def _power(self, base: str, exponent: int) -> str:
        result, square = None, base
        while exponent:
            if exponent & 1:
                result = square if result is None else self._binary("fmul", result, square)
            exponent >>= 1
            if exponent:
                square = self._binary("fmul", square, square)
        return result

    def _emit(self, e) -> str:
        if e.is_Number or isinstance(e, sp.NumberSymbol):
            if not (e.is_real and e.is_finite):
                raise ValueError(f"the number {e} is not a finite real number; a vector field must be real")
            return double(e)
        if e.is_Symbol:
            raise ValueError(f"the symbol {e} is neither a state variable nor a parameter")
        if e.is_Atom:
            raise ValueError(f"cannot compile {e}: a vector field must be a real function of real numbers")
        if e.is_Add:
            return self._sum(e.args)
        if e.is_Mul:
            return self._product(e)
        if e.is_Pow:
            return self._pow(*e.args)
        function = FUNCTIONS.get(type(e))
        if function is not None:
            return self._call(function, *(self.emit(a) for a in e.args))
        raise ValueError(f"cannot compile {e}: {type(e).__name__} is not among the functions the compiler knows "
                         f"({', '.join(sorted(FUNCTIONS_BY_NAME))})")

    def _sum(self, terms) -> str:
        total = None
        for term in terms:
            coefficient, rest = term.as_coeff_Mul()
            if coefficient == -1 and total is not None:
                total = self._binary("fsub", total, self.emit(rest))
            else:
                value = self.emit(term)
                total = value if total is None else self._binary("fadd", total, value)
        return total

    def _product(self, e) -> str:
        coefficient, rest = e.as_coeff_Mul()
        numerator = denominator = None
        for factor in sp.Mul.make_args(rest):
            base, exponent = factor.as_base_exp()
            if exponent.is_Integer and exponent < 0:
                value = self.emit(base if exponent == -1 else sp.Pow(base, -exponent, evaluate=False))
                denominator = value if denominator is None else self._binary("fmul", denominator, value)
            else:
                value = self.emit(factor)
                numerator = value if numerator is None else self._binary("fmul", numerator, value)
        if denominator is not None:
            numerator = self._binary("fdiv", double(1.0) if numerator is None else numerator, denominator)
        if coefficient == 1:
            return numerator
        if coefficient == -1:
            return self._instruction(f"fneg double {numerator}")
        return self._binary("fmul", double(coefficient), numerator)

    def _pow(self, base, exponent) -> str:
        if exponent.is_Integer:
            k = int(exponent)
            if k == 0:
                return double(1.0)
            power = self._power(self.emit(base), abs(k))
            return power if k > 0 else self._binary("fdiv", double(1.0), power)
        if exponent == sp.S.Half:
            return self._call("llvm.sqrt.f64", self.emit(base))
        if exponent == -sp.S.Half:
            return self._binary("fdiv", double(1.0), self._call("llvm.sqrt.f64", self.emit(base)))
        return self._call("llvm.pow.f64", self.emit(base), self.emit(exponent))
