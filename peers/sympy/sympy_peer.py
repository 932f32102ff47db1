"""The SymPy peer of wip-dynamics' kernels: what a user would otherwise build.

Reads the paper model's f and g of (13) (written by `cargo xtask
peer-expressions --out peers/sympy/expressions.txt`), runs SymPy's common
subexpression elimination (`cse`) on f2, on g and on f2 and g jointly, and
prints each as a Rust function with SymPy's own Rust printer (`rust_code`).
It also prints the state derivative f + g u generic over num-dual's
`DualNum<f64>`, the input of the forward-mode automatic-differentiation peer
of `jacobians`.

Run by hand (not by CI), from the workspace root:

    python3 -m pip install sympy==1.14.0
    cargo xtask peer-expressions --out peers/sympy/expressions.txt
    python3 peers/sympy/sympy_peer.py peers/sympy/expressions.txt peers/src/sympy.rs

The printed Rust is checked against wip-dynamics by `peers/tests/peers.rs`
(SymPy's Rust printer has had precedence bugs; that test would show one).
"""

import sys

import sympy
from sympy.parsing.sympy_parser import (
    convert_xor,
    parse_expr,
    standard_transformations,
)
from sympy.printing.rust import RustCodePrinter

PARAMETERS = {
    "M_b": "m_b",
    "M_w": "m_w",
    "R": "r",
    "c_z": "c_z",
    "b": "b",
    "I_xx": "i_xx",
    "I_yy": "i_yy",
    "I_zz": "i_zz",
    "I_wa": "i_wa",
    "I_wd": "i_wd",
    "g": "g",
}


def read(path):
    names = {n: sympy.Symbol(n) for n in PARAMETERS}
    for n in ["alpha", "theta", "alpha_dot", "v", "theta_dot"]:
        names[n] = sympy.Symbol(n)
    transformations = standard_transformations + (convert_xor,)
    expressions = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            name, text = line.split(" = ", 1)
            expressions[name] = parse_expr(
                text, local_dict=names, transformations=transformations
            )
    return expressions


def rename(expression):
    """Parameters take the Rust field names; sin/cos of the angles become plain
    symbols computed once, as the generated kernels take them."""
    replacements = {sympy.Symbol(k): sympy.Symbol(v) for k, v in PARAMETERS.items()}
    for angle in ["alpha", "theta"]:
        a = sympy.Symbol(angle)
        replacements[sympy.sin(a)] = sympy.Symbol("sin_" + angle)
        replacements[sympy.cos(a)] = sympy.Symbol("cos_" + angle)
    return expression.xreplace(replacements)


class F64Printer(RustCodePrinter):
    """SymPy's Rust printer with integers printed as floats: SymPy 1.14 prints
    the integer coefficient of `2*I_wa` as the Rust integer `2`, and
    `2*i_wa` does not compile against an f64 (the one change to its output)."""

    def _print_Integer(self, expr):
        return f"{float(expr)!r}"

    def _print_Pow(self, expr):
        # Integer exponents stay integers (`powi` takes an i32).
        base, exponent = expr.as_base_exp()
        if exponent.is_Integer:
            n = int(exponent)
            if n == -1:
                return f"(1.0 / ({self._print(base)}))"
            if n < 0:
                return f"(1.0 / ({self._print(base)}).powi({-n}))"
            return f"({self._print(base)}).powi({n})"
        return super()._print_Pow(expr)


def f64_function(name, doc, outputs):
    """A Rust function over f64 from SymPy's cse and rust_code."""
    replacements, reduced = sympy.cse([rename(e) for e in outputs])
    used = set()
    for _, e in replacements:
        used |= {str(s) for s in e.free_symbols}
    for e in reduced:
        used |= {str(s) for s in e.free_symbols}
    lines = ["/// " + doc, "#[allow(clippy::all, unused_parens)]", "#[must_use]"]
    arguments = ["sin_alpha", "cos_alpha", "alpha_dot", "v", "theta_dot"]
    signature = ", ".join(
        ("" if a in used else "_") + a + ": f64" for a in arguments
    )
    lines.append(
        f"pub fn {name}(p: &Params, {signature}) -> [f64; {len(outputs)}] {{"
    )
    for field in PARAMETERS.values():
        if field in used:
            lines.append(f"    let {field} = p.{field};")
    printer = F64Printer()
    for symbol, e in replacements:
        lines.append(f"    let {symbol} = {printer.doprint(e)};")
    lines.append("    [" + ", ".join(printer.doprint(e) for e in reduced) + "]")
    lines.append("}")
    return "\n".join(lines)


class GenericPrinter(RustCodePrinter):
    """SymPy's Rust printer with every number lifted into the dual type `D`."""

    def _print_Integer(self, expr):
        return f"D::from({float(expr)!r})"

    def _print_Rational(self, expr):
        return f"D::from({float(expr)!r})"

    def _print_Float(self, expr):
        return f"D::from({float(expr)!r})"

    def _print_Pow(self, expr):
        base, exponent = expr.as_base_exp()
        if exponent.is_Integer:
            n = int(exponent)
            if n == -1:
                return f"(D::from(1.0) / ({self._print(base)}))"
            if n < 0:
                return f"(D::from(1.0) / ({self._print(base)}).powi({-n}))"
            return f"({self._print(base)}).powi({n})"
        return super()._print_Pow(expr)


def generic_state_derivative(f, g):
    """ẋ = f + g u over D: DualNum<f64>, for forward-mode differentiation."""
    tau_r, tau_l = sympy.Symbol("tau_r"), sympy.Symbol("tau_l")
    outputs = [
        rename(f[i]) + rename(g[i][0]) * tau_r + rename(g[i][1]) * tau_l
        for i in range(7)
    ]
    replacements, reduced = sympy.cse(outputs)
    printer = GenericPrinter()
    lines = [
        "/// ẋ = f(x) + g(x) u of (13), generic over num-dual's `DualNum`: SymPy's",
        "/// cse and Rust printer, every number lifted into `D`.",
        "#[allow(clippy::all, unused_parens)]",
        "#[must_use]",
        "pub fn state_derivative_generic<D: DualNum<Primitive = f64> + Copy>(p: &Params, x: &[D; 7], u: &[D; 2]) -> [D; 7] {",
    ]
    for field in PARAMETERS.values():
        lines.append(f"    let {field} = D::from(p.{field});")
    lines += [
        "    let (sin_theta, cos_theta) = (x[2].sin(), x[2].cos());",
        "    let (sin_alpha, cos_alpha) = (x[3].sin(), x[3].cos());",
        "    let (alpha_dot, v, theta_dot) = (x[4], x[5], x[6]);",
        "    let (tau_r, tau_l) = (u[0], u[1]);",
    ]
    for symbol, e in replacements:
        lines.append(f"    let {symbol} = {printer.doprint(e)};")
    lines.append("    [" + ", ".join(printer.doprint(e) for e in reduced) + "]")
    lines.append("}")
    return "\n".join(lines)


def main():
    source, destination = sys.argv[1], sys.argv[2]
    e = read(source)
    f = [e[f"f_{i + 1}"] for i in range(7)]
    g = [[e[f"g_{i + 1}_{j + 1}"] for j in range(2)] for i in range(7)]
    f2 = f[4:7]
    g_lower = [g[i][j] for i in range(4, 7) for j in range(2)]
    parts = [
        "// @generated by peers/sympy/sympy_peer.py (SymPy "
        + sympy.__version__
        + ") from peers/sympy/expressions.txt. Do not edit by hand.",
        "//! The SymPy peer: f2, g and f2 and g jointly through SymPy's `cse` and",
        "//! `rust_code`, and ẋ generic over dual numbers.",
        "#![cfg_attr(rustfmt, rustfmt_skip)]",
        "use num_dual::DualNum;",
        "use wip_dynamics::Params;",
        f64_function("f2", "f₂ of (14): `[α̈, v̇, θ̈]` at zero torque.", f2),
        f64_function("g", "Rows 5–7 of g of (13), row by row.", g_lower),
        f64_function("f2_and_g", "f₂ and rows 5–7 of g, jointly.", f2 + g_lower),
        generic_state_derivative(f, g),
    ]
    header = "\n".join(parts[:6])
    with open(destination, "w", encoding="utf-8") as out:
        out.write(header + "\n\n" + "\n\n".join(parts[6:]) + "\n")


if __name__ == "__main__":
    main()
