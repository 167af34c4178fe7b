"""A small solver-neutral MILP: variables, linear expressions, constraints, objective.

The builders write the thesis's models in this form; a backend
(:mod:`robocell_cli.milp.backends`) translates it for a solver.  Keeping our own tiny model
means the builders import no solver and every backend sees the same problem.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal


@dataclass(frozen=True)
class Var:
    """A decision variable (an index into :attr:`LinearModel.variables`)."""

    index: int
    name: str

    def __add__(self, other: ExprLike) -> Expr:
        return Expr.of(self) + other

    __radd__ = __add__

    def __sub__(self, other: ExprLike) -> Expr:
        return Expr.of(self) - other

    def __rsub__(self, other: ExprLike) -> Expr:
        return Expr.of(other) - self

    def __mul__(self, k: float) -> Expr:
        return Expr.of(self) * k

    __rmul__ = __mul__

    def __neg__(self) -> Expr:
        return Expr.of(self) * -1.0


@dataclass
class Expr:
    """``constant + sum(coefficient * variable)``."""

    terms: dict[int, float] = field(default_factory=dict)
    constant: float = 0.0

    @staticmethod
    def of(value: ExprLike) -> Expr:
        """Wrap a variable, a number or an expression (copied) as an expression."""
        if isinstance(value, Expr):
            return Expr(dict(value.terms), value.constant)
        if isinstance(value, Var):
            return Expr({value.index: 1.0})
        return Expr({}, float(value))

    def __add__(self, other: ExprLike) -> Expr:
        out = Expr.of(self)
        o = Expr.of(other)
        for k, c in o.terms.items():
            out.terms[k] = out.terms.get(k, 0.0) + c
        out.constant += o.constant
        return out

    __radd__ = __add__

    def __sub__(self, other: ExprLike) -> Expr:
        return self + Expr.of(other) * -1.0

    def __rsub__(self, other: ExprLike) -> Expr:
        return Expr.of(other) - self

    def __mul__(self, k: float) -> Expr:
        return Expr({i: c * k for i, c in self.terms.items()}, self.constant * k)

    __rmul__ = __mul__

    def __neg__(self) -> Expr:
        return self * -1.0


ExprLike = Expr | Var | float | int


@dataclass(frozen=True)
class VariableSpec:
    """Bounds and type of one variable."""

    name: str
    lb: float
    ub: float
    integer: bool
    energy: bool = False
    """A movement energy (J, eq. 3.37's E_i): the rows that hold it carry energy data, which
    reaches a solver rounded (:func:`robocell_cli.milp.backends.solver_numbers`)."""


@dataclass(frozen=True)
class Constraint:
    """``lb <= sum(coefficient * variable) <= ub`` with a name saying which family it is."""

    name: str
    terms: dict[int, float]
    lb: float
    ub: float


@dataclass
class LinearModel:
    """A MILP in solver-neutral form."""

    name: str
    variables: list[VariableSpec] = field(default_factory=list)
    constraints: list[Constraint] = field(default_factory=list)
    objective: Expr = field(default_factory=Expr)
    sense: Literal["min", "max"] = "min"

    def add_var(
        self,
        name: str,
        lb: float = 0.0,
        ub: float = math.inf,
        integer: bool = False,
        *,
        energy: bool = False,
    ) -> Var:
        """Add a variable and return it (``energy``: see :attr:`VariableSpec.energy`)."""
        if lb > ub:
            raise ValueError(f"variable {name}: lower bound {lb} above upper bound {ub}")
        self.variables.append(VariableSpec(name, lb, ub, integer, energy))
        return Var(len(self.variables) - 1, name)

    def _add(self, name: str, expr: Expr, lb: float, ub: float) -> None:
        terms = {i: c for i, c in expr.terms.items() if c != 0.0}
        self.constraints.append(Constraint(name, terms, lb - expr.constant, ub - expr.constant))

    def add_le(self, name: str, lhs: ExprLike, rhs: ExprLike) -> None:
        """``lhs <= rhs``."""
        self._add(name, Expr.of(lhs) - rhs, -math.inf, 0.0)

    def add_eq(self, name: str, lhs: ExprLike, rhs: ExprLike) -> None:
        """``lhs == rhs``."""
        self._add(name, Expr.of(lhs) - rhs, 0.0, 0.0)

    def set_objective(self, expr: ExprLike, sense: Literal["min", "max"]) -> None:
        """Set the objective."""
        self.objective = Expr.of(expr)
        self.sense = sense

    @property
    def integer_count(self) -> int:
        """Number of integer variables."""
        return sum(v.integer for v in self.variables)


def total(items: Iterable[ExprLike]) -> Expr:
    """Sum of expressions."""
    out = Expr()
    for item in items:
        out = out + item
    return out
