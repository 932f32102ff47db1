//! The one canonical simplifier and exact zero test of the project.
//!
//! Every expression of the model is rational in the parameters, the generalized
//! velocities and accelerations, and the sines and cosines of the angles. An
//! [`Expr`] stores such an expression as a Symbolica rational polynomial over a
//! fixed variable map in which `sin_a` and `cos_a` are independent variables for
//! each angle `a`, and keeps it in a canonical form modulo `sin_a² + cos_a² − 1`:
//!
//! 1. the numerator and the denominator have degree at most one in every `sin_a`
//!    (each `sin_a^k` is rewritten as `sin_a^(k mod 2) (1 − cos_a²)^(k div 2)`);
//! 2. the denominator contains no `sin_a` at all (it is multiplied, with the
//!    numerator, by its conjugate under `sin_a → −sin_a`);
//! 3. numerator and denominator are coprime, with Symbolica's normalisation.
//!
//! The field of fractions of `ℚ[params, cos_a, sin_a] / (sin_a² + cos_a² − 1)` is
//! a degree-two extension of `ℚ(params, cos_a)` with basis `{1, sin_a}`, so every
//! element has exactly one such representation: two expressions are equal modulo
//! `sin² + cos² = 1` if and only if their canonical forms are identical, and an
//! expression is zero if and only if its canonical numerator is the zero
//! polynomial. This is an exact proof, not a numerical test.
//!
//! Why one file of over 700 lines: it holds one type, [`Expr`], whose
//! invariant (the canonical form above) every constructor, operation and
//! rewriting rule here must keep; split across files, each part would have to
//! reach into the representation of the others. It is also the only place
//! that speaks Symbolica's polynomial API.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::{Arc, OnceLock};

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};
use symbolica::domains::integer::{Integer, IntegerRing, Z};
use symbolica::domains::rational::Q;
use symbolica::domains::rational_polynomial::{FromNumeratorAndDenominator, RationalPolynomial};
use symbolica::poly::polynomial::MultivariatePolynomial;
use symbolica::poly::PolyVariable;
use symbolica::printer::{CanonicalOrderingSettings, PrintOptions};
use symbolica::symbol;

use crate::variables::{Angle, Argument, Var, ANGLES, COUNT};

/// A polynomial with integer coefficients over the project's variable map.
pub(crate) type Poly = MultivariatePolynomial<IntegerRing, u16>;
/// A rational function with integer coefficients over the project's variable map.
pub(crate) type RationalFunction = RationalPolynomial<IntegerRing, u16>;

/// An error of the algebra layer: an expression outside the supported class.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AlgebraError {
    /// The expression uses a symbol that is not in the variable map.
    UnknownSymbol(String),
    /// The expression uses a function other than `sin` or `cos` of an integer multiple of an angle.
    UnsupportedFunction(String),
    /// The expression has a non-integer power or a power of a non-polynomial.
    UnsupportedPower(String),
    /// A division by an expression that is exactly zero.
    DivisionByZero,
    /// A linear system has no unique solution.
    SingularSystem(String),
    /// A number that should be an exact decimal is not one.
    NotExact(String),
    /// Symbolica's evaluator could not turn expressions into instructions.
    Evaluation(String),
    /// An expression was evaluated without a value for a variable it uses.
    MissingValue(String),
    /// A printed formula (a transcription of the paper) does not parse.
    Transcription {
        /// The check or equation it belongs to.
        id: String,
        /// Why it does not parse.
        cause: Box<AlgebraError>,
    },
}

impl fmt::Display for AlgebraError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AlgebraError::UnknownSymbol(s) => write!(
                f,
                "unknown symbol `{s}`: expressions may use only the variables of wip_derive::variables (the model's parameters, coordinates, velocities, accelerations, inputs and the proofs' symbols)"
            ),
            AlgebraError::UnsupportedFunction(s) => write!(
                f,
                "unsupported function `{s}`: only sin and cos of an integer multiple of one of the angles {ANGLES:?} are accepted"
            ),
            AlgebraError::UnsupportedPower(s) => {
                write!(f, "unsupported power `{s}`: only integer powers are accepted")
            }
            AlgebraError::DivisionByZero => write!(f, "division by an expression that is exactly zero"),
            AlgebraError::SingularSystem(s) => write!(f, "singular linear system: {s}"),
            AlgebraError::NotExact(s) => write!(f, "not an exact decimal: {s}"),
            AlgebraError::Evaluation(s) => write!(f, "{s}"),
            AlgebraError::MissingValue(s) => {
                write!(f, "no value given for `{s}`, which the expression uses")
            }
            AlgebraError::Transcription { id, cause } => {
                write!(f, "transcription of {id} does not parse: {cause}")
            }
        }
    }
}

impl std::error::Error for AlgebraError {}

/// The fixed variable map shared by every [`Expr`]: the variables of
/// [`crate::variables`], in their order, as Symbolica symbols.
pub(crate) struct VariableMap {
    variables: Arc<Vec<PolyVariable>>,
    symbols: Vec<Symbol>,
    by_name: BTreeMap<&'static str, Var>,
}

impl VariableMap {
    fn build() -> VariableMap {
        let symbols: Vec<Symbol> = Var::all().map(|v| symbol!(v.name())).collect();
        let variables = Arc::new(symbols.iter().map(|s| PolyVariable::from(*s)).collect());
        let by_name = Var::all().map(|v| (v.name(), v)).collect();
        VariableMap {
            variables,
            symbols,
            by_name,
        }
    }

    /// The process-wide variable map.
    pub(crate) fn get() -> &'static VariableMap {
        static MAP: OnceLock<VariableMap> = OnceLock::new();
        MAP.get_or_init(VariableMap::build)
    }

    /// The variable with this name, for parsed text.
    fn by_name(&self, name: &str) -> Option<Var> {
        self.by_name.get(name).copied()
    }

    /// The Symbolica symbol of a variable. Symbolica namespaces symbols by
    /// crate, so other modules must take the symbols from here.
    pub(crate) fn symbol(&self, variable: Var) -> Symbol {
        self.symbols[variable.index()]
    }

    fn angle_of_symbol(&self, s: Symbol) -> Option<Angle> {
        let name = s.get_stripped_name();
        ANGLES.into_iter().find(|a| a.name() == name)
    }
}

/// An exact expression in canonical form (see the module documentation).
#[derive(Clone)]
pub struct Expr {
    rational: RationalFunction,
    /// The floating-point form [`Expr::evaluate`] sums, made at its first
    /// call and kept with the expression (and its clones), so that an oracle
    /// evaluating one expression at many points converts it once.
    floating: OnceLock<Arc<FloatingForm>>,
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        self.rational == other.rational
    }
}

impl Eq for Expr {}

/// A polynomial's terms with their integer coefficients rounded once to the
/// nearest f64 (through their exact decimal spelling, which Rust's parser
/// rounds correctly), each with the (variable, power) pairs of its non-zero
/// powers.
#[derive(Debug)]
struct FloatingPolynomial {
    terms: Vec<(f64, Vec<(usize, i32)>)>,
}

impl FloatingPolynomial {
    fn new(p: &Poly) -> FloatingPolynomial {
        let terms = (0..p.nterms())
            .map(|i| {
                let coefficient = p.coefficients[i]
                    .to_string()
                    .parse::<f64>()
                    .unwrap_or(f64::NAN);
                let powers = p
                    .exponents(i)
                    .iter()
                    .enumerate()
                    .filter(|(_, power)| **power > 0)
                    .map(|(variable, power)| (variable, i32::from(*power)))
                    .collect();
                (coefficient, powers)
            })
            .collect();
        FloatingPolynomial { terms }
    }

    /// Σ coefficient · Π x^power, term by term.
    fn evaluate(&self, point: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(coefficient, powers)| {
                powers
                    .iter()
                    .fold(*coefficient, |product, (variable, power)| {
                        product * point[*variable].powi(*power)
                    })
            })
            .sum()
    }
}

/// The floating-point form of an expression: its numerator and denominator,
/// and the variables it depends on.
#[derive(Debug)]
struct FloatingForm {
    numerator: FloatingPolynomial,
    denominator: FloatingPolynomial,
    variables: Vec<Var>,
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.canonical_string())
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.canonical_string())
    }
}

/// Rewrites `sin^k` as `sin^(k mod 2) (1 − cos²)^(k div 2)` for one angle.
fn reduce_angle(p: &Poly, sine: usize, cosine: usize) -> Poly {
    if p.is_zero() || p.degree(sine) < 2 {
        return p.clone();
    }
    let nvars = p.nvars();
    // Group the terms by k div 2, keeping sin^(k mod 2).
    let mut buckets: BTreeMap<u16, Poly> = BTreeMap::new();
    for i in 0..p.nterms() {
        let mut exponents = p.exponents(i).to_vec();
        let power = exponents[sine];
        exponents[sine] = power % 2;
        let bucket = buckets.entry(power / 2).or_insert_with(|| p.zero());
        bucket.append_monomial(p.coefficients[i].clone(), &exponents);
    }
    let mut cosine_squared = vec![0u16; nvars];
    cosine_squared[cosine] = 2;
    let one_minus_cosine_squared = p.one() - p.monomial(Integer::one(), cosine_squared);
    let mut result = p.zero();
    for (half_power, bucket) in buckets {
        if half_power == 0 {
            result = result + bucket;
        } else {
            result = result + bucket * &one_minus_cosine_squared.pow(half_power as usize);
        }
    }
    result
}

/// The terms of a polynomial as [`Expr::readable_terms`] writes them.
fn readable_terms(p: &Poly) -> Vec<String> {
    if p.is_zero() {
        return vec!["0".to_string()];
    }
    let mut terms: Vec<(std::cmp::Reverse<u32>, String, String)> = Vec::new();
    for i in 0..p.nterms() {
        let mut degree = 0u32;
        let mut factors = Vec::new();
        for (index, &power) in p.exponents(i).iter().enumerate() {
            if power == 0 {
                continue;
            }
            degree += u32::from(power);
            let written = match ANGLES
                .iter()
                .find(|a| a.sine().index() == index || a.cosine().index() == index)
            {
                Some(a) if a.sine().index() == index => format!("sin({})", a.name()),
                Some(a) => format!("cos({})", a.name()),
                None => name_at(index).to_string(),
            };
            factors.push(if power == 1 {
                written
            } else {
                format!("{written}^{power}")
            });
        }
        let monomial = factors.join("*");
        let coefficient = p.coefficients[i].to_string();
        let (sign, magnitude) = match coefficient.strip_prefix('-') {
            Some(magnitude) => ("-", magnitude.to_string()),
            None => ("", coefficient),
        };
        let term = match (magnitude.as_str(), monomial.is_empty()) {
            (_, true) => format!("{sign}{magnitude}"),
            ("1", false) => format!("{sign}{monomial}"),
            (_, false) => format!("{sign}{magnitude}*{monomial}"),
        };
        terms.push((std::cmp::Reverse(degree), monomial, term));
    }
    terms.sort();
    terms.into_iter().map(|(_, _, term)| term).collect()
}

/// A polynomial as a sum over monomials of some variables: each entry is the
/// exponents of those variables, in the order asked for, and its coefficient.
pub type Split = Vec<(Vec<u16>, Expr)>;

fn split_polynomial(p: &Poly, indices: &[usize]) -> Split {
    let mut groups: BTreeMap<Vec<u16>, Poly> = BTreeMap::new();
    for i in 0..p.nterms() {
        let mut exponents = p.exponents(i).to_vec();
        let key: Vec<u16> = indices.iter().map(|&k| exponents[k]).collect();
        for &k in indices {
            exponents[k] = 0;
        }
        groups
            .entry(key)
            .or_insert_with(|| p.zero())
            .append_monomial(p.coefficients[i].clone(), &exponents);
    }
    groups
        .into_iter()
        .map(|(key, coefficient)| (key, Expr::from_poly(coefficient)))
        .collect()
}

/// Replaces `sin → −sin` for one angle.
fn conjugate_angle(p: &Poly, sine: usize) -> Poly {
    let mut q = p.clone();
    for i in 0..q.nterms() {
        if q.exponents(i)[sine] % 2 == 1 {
            q.coefficients[i] = -q.coefficients[i].clone();
        }
    }
    q
}

/// The name of the variable at a position of the map.
fn name_at(index: usize) -> &'static str {
    Var::all().nth(index).map_or("?", Var::name)
}

fn reduce_all(p: &Poly) -> Poly {
    let mut q = p.clone();
    for angle in ANGLES {
        q = reduce_angle(&q, angle.sine().index(), angle.cosine().index());
    }
    q
}

impl Expr {
    fn from_rational(r: RationalFunction) -> Expr {
        let mut numerator = reduce_all(&r.numerator);
        let mut denominator = reduce_all(&r.denominator);
        for angle in ANGLES {
            let (sine, cosine) = (angle.sine().index(), angle.cosine().index());
            if denominator.degree(sine) > 0 {
                let conjugate = conjugate_angle(&denominator, sine);
                numerator = reduce_all(&(numerator * &conjugate));
                denominator = reduce_angle(&(denominator * &conjugate), sine, cosine);
            }
        }
        Expr::from_canonical(RationalFunction::from_num_den(
            numerator,
            denominator,
            &Z,
            true,
        ))
    }

    /// An expression from a rational function already in canonical form.
    fn from_canonical(rational: RationalFunction) -> Expr {
        Expr {
            rational,
            floating: OnceLock::new(),
        }
    }

    fn from_poly(p: Poly) -> Expr {
        let one = p.one();
        Expr::from_rational(RationalFunction::from_num_den(p, one, &Z, false))
    }

    fn empty_poly() -> Poly {
        Poly::new(&Z, None, VariableMap::get().variables.clone())
    }

    /// The integer constant `n`.
    pub fn int(n: i64) -> Expr {
        let p = Expr::empty_poly();
        let c = p.constant(Integer::from(n));
        Expr::from_poly(c)
    }

    /// The rational constant `numerator / denominator`, or an error for a zero denominator.
    pub fn ratio(numerator: i64, denominator: i64) -> Result<Expr, AlgebraError> {
        Expr::int(numerator).checked_div(&Expr::int(denominator))
    }

    /// `self / divisor`, or an error when the divisor is exactly zero.
    pub fn checked_div(&self, divisor: &Expr) -> Result<Expr, AlgebraError> {
        if divisor.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(Expr::from_rational(&self.rational / &divisor.rational))
    }

    /// Zero.
    pub fn zero() -> Expr {
        Expr::int(0)
    }

    /// One.
    pub fn one() -> Expr {
        Expr::int(1)
    }

    fn variable_index(index: usize) -> Expr {
        let p = Expr::empty_poly();
        let mut exponents = vec![0u16; p.nvars()];
        exponents[index] = 1;
        Expr::from_poly(p.monomial(Integer::one(), exponents))
    }

    /// A variable. Angles are not variables: use [`Expr::sin`] and [`Expr::cos`].
    pub fn var(variable: Var) -> Expr {
        Expr::variable_index(variable.index())
    }

    /// `sin(angle)`.
    pub fn sin(angle: Angle) -> Expr {
        Expr::var(angle.sine())
    }

    /// `cos(angle)`.
    pub fn cos(angle: Angle) -> Expr {
        Expr::var(angle.cosine())
    }

    /// Parses Symbolica syntax, e.g. `"M_b*g*(R + c_z*cos(alpha))"`. Accepts
    /// `sin(k*a)` and `cos(k*a)` for an integer `k` and an angle `a`.
    pub fn parse(text: &str) -> Result<Expr, AlgebraError> {
        let atom = symbolica::parse!(text);
        Expr::from_atom(&atom)
    }

    /// Converts a Symbolica expression. Multiple angles are expanded
    /// (`sin(2a) = 2 sin(a) cos(a)`, ...), then the result is canonicalised.
    pub(crate) fn from_atom(atom: &Atom) -> Result<Expr, AlgebraError> {
        convert(atom.as_view())
    }

    /// Whether the expression is exactly zero modulo sin² + cos² = 1.
    pub fn is_zero(&self) -> bool {
        self.rational.numerator.is_zero()
    }

    /// Whether two expressions are exactly equal modulo sin² + cos² = 1.
    pub fn equals(&self, other: &Expr) -> bool {
        // Both sides are canonical, so equality is structural.
        self == other
    }

    /// The numerator as an expression.
    pub fn numerator(&self) -> Expr {
        Expr::from_poly(self.rational.numerator.clone())
    }

    /// The denominator as an expression.
    pub fn denominator(&self) -> Expr {
        Expr::from_poly(self.rational.denominator.clone())
    }

    /// Whether every coefficient of the canonical numerator has one sign, every
    /// coefficient of the canonical denominator has one sign, and the two agree:
    /// then the expression is positive wherever every variable in it is
    /// positive (a sufficient certificate, not a necessary one).
    pub fn is_positive_for_positive_variables(&self) -> bool {
        let sign = |p: &Poly| -> Option<bool> {
            let negative = p.coefficients.first()?.is_negative();
            p.coefficients
                .iter()
                .all(|c| c.is_negative() == negative)
                .then_some(negative)
        };
        match (
            sign(&self.rational.numerator),
            sign(&self.rational.denominator),
        ) {
            (Some(n), Some(d)) => n == d,
            _ => false,
        }
    }

    /// Whether the expression contains a variable, or the sine or cosine of an angle.
    pub fn depends_on(&self, argument: impl Into<Argument>) -> bool {
        let contains = |v: Var| {
            self.rational.numerator.contains(v.index())
                || self.rational.denominator.contains(v.index())
        };
        match argument.into() {
            Argument::Var(v) => contains(v),
            Argument::Angle(a) => contains(a.sine()) || contains(a.cosine()),
        }
    }

    /// `1 / self`, or an error when `self` is exactly zero.
    pub fn inverse(&self) -> Result<Expr, AlgebraError> {
        if self.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(Expr::from_rational(self.rational.clone().inv()))
    }

    /// `self^n` for a non-negative integer `n`.
    pub fn pow(&self, n: u64) -> Expr {
        Expr::from_rational(self.rational.pow(n))
    }

    /// The numerator and the denominator, each written as a sum over the
    /// distinct monomials of `variables`: `(exponents of variables, coefficient)`,
    /// the coefficient a polynomial in the other variables. For code generation:
    /// the coefficients that depend on the parameters only are computed once.
    pub fn split_by(&self, variables: &[Var]) -> (Split, Split) {
        let indices: Vec<usize> = variables.iter().map(|v| v.index()).collect();
        (
            split_polynomial(&self.rational.numerator, &indices),
            split_polynomial(&self.rational.denominator, &indices),
        )
    }

    /// The partial derivative with respect to a variable of the map.
    fn partial_index(&self, index: usize) -> Expr {
        Expr::from_rational(self.rational.derivative(index))
    }

    /// The partial derivative with respect to a variable, or with respect to
    /// an angle (`∂/∂a = cos a ∂/∂sin a − sin a ∂/∂cos a`).
    pub fn partial(&self, argument: impl Into<Argument>) -> Expr {
        match argument.into() {
            Argument::Var(v) => self.partial_index(v.index()),
            Argument::Angle(a) => {
                let by_sine = self.partial_index(a.sine().index());
                let by_cosine = self.partial_index(a.cosine().index());
                let (c, s) = (Expr::cos(a), Expr::sin(a));
                &(&c * &by_sine) - &(&s * &by_cosine)
            }
        }
    }

    /// Substitutes variables by expressions, all at once; an error only when
    /// the substitution makes the denominator exactly zero.
    pub fn substitute(&self, replacements: &[(Var, &Expr)]) -> Result<Expr, AlgebraError> {
        let map = VariableMap::get();
        let by_symbol: Vec<(Symbol, Atom)> = replacements
            .iter()
            .map(|(variable, value)| (map.symbol(*variable), value.rational.to_expression()))
            .collect();
        // Numerator and denominator are substituted apart, the denominator first:
        // a substitution that makes it zero is an error here, instead of an
        // infinity that the conversion back to a rational function cannot take.
        let apply = |part: Expr| -> Result<Expr, AlgebraError> {
            let atom = part.rational.to_expression();
            let replaced = atom.replace_map(|term, _context, out| {
                if let Some(s) = term.get_symbol() {
                    if let Some((_, value)) = by_symbol.iter().find(|(t, _)| *t == s) {
                        **out = value.clone();
                    }
                }
            });
            convert_internal(replaced.as_view())
        };
        let denominator = apply(self.denominator())?;
        if denominator.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        apply(self.numerator())?.checked_div(&denominator)
    }

    /// The expression as a Symbolica atom, with `sin_a` and `cos_a` written as
    /// `sin(a)` and `cos(a)`.
    pub(crate) fn to_atom(&self) -> Atom {
        let map = VariableMap::get();
        let atom = self.rational.to_expression();
        atom.replace_map(|term, _context, out| {
            if let Some(s) = term.get_symbol() {
                for angle in ANGLES {
                    if s == map.symbol(angle.sine()) {
                        **out = Atom::var(symbol!(angle.name())).sin();
                    } else if s == map.symbol(angle.cosine()) {
                        **out = Atom::var(symbol!(angle.name())).cos();
                    }
                }
            }
        })
    }

    /// The expression as a Symbolica atom over the variables of the map, with
    /// the sines and cosines as the plain symbols `sin_a`, `cos_a` (for code
    /// generation, where they are computed once).
    pub(crate) fn to_polynomial_atom(&self) -> Atom {
        self.rational.to_expression()
    }

    /// A deterministic string of the canonical form, without namespaces.
    pub fn canonical_string(&self) -> String {
        self.to_atom().to_canonically_ordered_string(
            CanonicalOrderingSettings::new()
                .include_namespace(false)
                .include_attributes(false),
        )
    }

    /// The numerator's and the denominator's terms in a conventional
    /// mathematical form, for review (snapshots, reports): a term is its
    /// integer coefficient (omitted when it is ±1) and its factors in the
    /// variable map's order, `sin_a` and `cos_a` written `sin(a)` and `cos(a)`,
    /// powers as `^k`, e.g. `-I_xx*cos(alpha)^2`. Terms are sorted by
    /// descending total degree, then by their factors as written; the sorting
    /// and the canonical form make the result deterministic.
    pub fn readable_terms(&self) -> (Vec<String>, Vec<String>) {
        (
            readable_terms(&self.rational.numerator),
            readable_terms(&self.rational.denominator),
        )
    }

    /// [`Expr::readable_terms`] as one line: `numerator` or
    /// `(numerator)/(denominator)`, terms joined by ` + ` and ` - `.
    pub fn readable(&self) -> String {
        let (numerator, denominator) = self.readable_terms();
        let join = |terms: &[String]| -> String {
            let mut out = String::new();
            for (i, term) in terms.iter().enumerate() {
                match (i, term.strip_prefix('-')) {
                    (0, _) => out.push_str(term),
                    (_, Some(rest)) => {
                        out.push_str(" - ");
                        out.push_str(rest);
                    }
                    (_, None) => {
                        out.push_str(" + ");
                        out.push_str(term);
                    }
                }
            }
            out
        };
        if denominator == ["1"] {
            join(&numerator)
        } else {
            format!("({})/({})", join(&numerator), join(&denominator))
        }
    }

    /// LaTeX of the canonical form, with the paper's symbols (`\\alpha`,
    /// `\\dot{\\theta}`, `I_{xx}`, ...).
    pub fn to_latex(&self) -> String {
        latex_symbols(&format!(
            "{}",
            self.to_atom().printer(PrintOptions::latex())
        ))
    }

    /// A readable one-line form (Symbolica's default printer), for people.
    pub fn pretty(&self) -> String {
        format!("{}", self.to_atom())
    }

    /// Number of terms in the numerator and denominator.
    pub fn size(&self) -> (usize, usize) {
        (
            self.rational.numerator.nterms(),
            self.rational.denominator.nterms(),
        )
    }

    /// Evaluates in floating point. Angles are given as angles (their sine and
    /// cosine are computed); every other variable the expression contains must
    /// have a value, or the error names it. The numerator and the denominator
    /// are summed term by term, with the integer coefficients rounded to f64
    /// at the first call and kept for the next.
    pub fn evaluate(&self, values: &BTreeMap<Argument, f64>) -> Result<f64, AlgebraError> {
        let mut point = vec![0.0f64; COUNT];
        let mut given = [false; COUNT];
        for (argument, value) in values {
            match argument {
                Argument::Angle(a) => {
                    point[a.sine().index()] = value.sin();
                    point[a.cosine().index()] = value.cos();
                    given[a.sine().index()] = true;
                    given[a.cosine().index()] = true;
                }
                Argument::Var(v) => {
                    point[v.index()] = *value;
                    given[v.index()] = true;
                }
            }
        }
        let form = self.floating.get_or_init(|| {
            Arc::new(FloatingForm {
                numerator: FloatingPolynomial::new(&self.rational.numerator),
                denominator: FloatingPolynomial::new(&self.rational.denominator),
                variables: Var::all().filter(|v| self.depends_on(*v)).collect(),
            })
        });
        if let Some(missing) = form.variables.iter().find(|v| !given[v.index()]) {
            return Err(AlgebraError::MissingValue(missing.name().to_string()));
        }
        Ok(form.numerator.evaluate(&point) / form.denominator.evaluate(&point))
    }
}

/// Builds `(cos(k a), sin(k a))` from `(cos a, sin a)` by repeated angle addition.
fn multiple_angle(k: i64, cosine: &Expr, sine: &Expr) -> (Expr, Expr) {
    let (mut c, mut s) = (Expr::one(), Expr::zero());
    for _ in 0..k.unsigned_abs() {
        let next_c = &(&c * cosine) - &(&s * sine);
        let next_s = &(&s * cosine) + &(&c * sine);
        c = next_c;
        s = next_s;
    }
    if k < 0 {
        s = -&s;
    }
    (c, s)
}

/// Recognises `k * a` for an integer `k` and an angle `a`.
fn integer_multiple_of_angle(view: AtomView<'_>) -> Option<(i64, Angle)> {
    let map = VariableMap::get();
    match view {
        AtomView::Var(_) => view
            .get_symbol()
            .and_then(|s| map.angle_of_symbol(s))
            .map(|a| (1, a)),
        AtomView::Mul(m) => {
            let mut factor: Option<i64> = None;
            let mut angle: Option<Angle> = None;
            for child in m.iter() {
                match child {
                    AtomView::Num(_) => {
                        let value: i64 = child.to_owned().to_string().parse().ok()?;
                        factor = Some(factor.unwrap_or(1) * value);
                    }
                    AtomView::Var(_) => {
                        if angle.is_some() {
                            return None;
                        }
                        angle = child.get_symbol().and_then(|s| map.angle_of_symbol(s));
                        angle?;
                    }
                    _ => return None,
                }
            }
            Some((factor.unwrap_or(1), angle?))
        }
        _ => None,
    }
}

fn convert(view: AtomView<'_>) -> Result<Expr, AlgebraError> {
    let map = VariableMap::get();
    match view {
        AtomView::Num(_) => {
            let r = view
                .to_owned()
                .to_rational_polynomial(&Q, &Z, &map.variables);
            Ok(Expr::from_rational(r))
        }
        AtomView::Var(_) => {
            let s = view.get_symbol().ok_or_else(|| {
                AlgebraError::UnknownSymbol(format!(
                    "a variable without a symbol: {}",
                    view.to_owned()
                ))
            })?;
            let name = s.get_stripped_name();
            if map.angle_of_symbol(s).is_some() {
                return Err(AlgebraError::UnsupportedFunction(format!(
                    "bare angle `{name}` (angles may appear only inside sin and cos)"
                )));
            }
            map.by_name(name)
                .map(Expr::var)
                .ok_or_else(|| AlgebraError::UnknownSymbol(name.to_string()))
        }
        AtomView::Fun(f) => {
            let head = f.get_symbol();
            let is_sin = head == Symbol::SIN;
            let is_cos = head == Symbol::COS;
            if (!is_sin && !is_cos) || f.get_nargs() != 1 {
                return Err(AlgebraError::UnsupportedFunction(
                    view.to_owned().to_string(),
                ));
            }
            let argument = f.iter().next().ok_or_else(|| {
                AlgebraError::UnsupportedFunction(format!(
                    "{} without an argument",
                    view.to_owned()
                ))
            })?;
            let (k, angle) = integer_multiple_of_angle(argument)
                .ok_or_else(|| AlgebraError::UnsupportedFunction(view.to_owned().to_string()))?;
            let (c, s) = multiple_angle(k, &Expr::cos(angle), &Expr::sin(angle));
            Ok(if is_sin { s } else { c })
        }
        AtomView::Pow(p) => {
            let (base, exponent) = p.get_base_exp();
            let n: i64 = match exponent {
                AtomView::Num(_) => exponent
                    .to_owned()
                    .to_string()
                    .parse()
                    .map_err(|_| AlgebraError::UnsupportedPower(view.to_owned().to_string()))?,
                _ => return Err(AlgebraError::UnsupportedPower(view.to_owned().to_string())),
            };
            let b = convert(base)?;
            if n >= 0 {
                Ok(b.pow(n as u64))
            } else {
                Ok(b.inverse()?.pow(n.unsigned_abs()))
            }
        }
        AtomView::Mul(m) => {
            let mut result = Expr::one();
            for child in m.iter() {
                result = &result * &convert(child)?;
            }
            Ok(result)
        }
        AtomView::Add(a) => {
            let mut result = Expr::zero();
            for child in a.iter() {
                result = &result + &convert(child)?;
            }
            Ok(result)
        }
    }
}

/// Converts an atom that uses only variables of the map (no sin or cos).
fn convert_internal(view: AtomView<'_>) -> Result<Expr, AlgebraError> {
    let map = VariableMap::get();
    for s in view.get_all_symbols(false) {
        if map.by_name(s.get_stripped_name()).is_none() {
            return Err(AlgebraError::UnknownSymbol(
                s.get_stripped_name().to_string(),
            ));
        }
    }
    let r = view
        .to_owned()
        .to_rational_polynomial(&Q, &Z, &map.variables);
    Ok(Expr::from_rational(r))
}

macro_rules! binary_operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                Expr::from_rational(&self.rational $op &rhs.rational)
            }
        }
    };
}

binary_operator!(Add, add, +);
binary_operator!(Sub, sub, -);
binary_operator!(Mul, mul, *);

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::from_canonical(-self.rational.clone())
    }
}

/// The LaTeX of one variable name of the map (or of an angle).
pub fn latex_name(name: &str) -> String {
    fn base(name: &str) -> String {
        match name {
            "theta" => "\\theta".into(),
            "alpha" => "\\alpha".into(),
            "phi_r" => "\\phi_r".into(),
            "phi_l" => "\\phi_l".into(),
            "tau_r" => "\\tau_r".into(),
            "tau_l" => "\\tau_l".into(),
            _ => match name.split_once('_') {
                Some((head, tail)) if tail.len() > 1 => format!("{head}_{{{tail}}}"),
                _ => name.to_string(),
            },
        }
    }
    if let Some(stem) = name.strip_suffix("_ddot") {
        return format!("\\ddot{{{}}}", base(stem));
    }
    if let Some(stem) = name.strip_suffix("_dot") {
        return format!("\\dot{{{}}}", base(stem));
    }
    base(name)
}

/// Rewrites the identifiers of a LaTeX string (not the `\\commands`) with [`latex_name`].
fn latex_symbols(latex: &str) -> String {
    let mut out = String::with_capacity(latex.len());
    let chars: Vec<char> = latex.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '\\' {
            // Copy a LaTeX command unchanged.
            out.push(c);
            i += 1;
            while i < chars.len() && chars[i].is_ascii_alphabetic() {
                out.push(chars[i]);
                i += 1;
            }
        } else if c.is_ascii_alphabetic() {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let word: String = chars[start..i].iter().collect();
            out.push_str(&latex_name(&word));
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}
