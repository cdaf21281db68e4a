"""Arithmetic whose results are the same bits on every x86-64 processor, at any thread count.

A float sum depends on the order of its terms, and BLAS and convolution kernels order them by
the processor's vector width, caches and threads; library exponentials differ in the last bit
between instruction sets (numpy uses Intel's SVML on AVX-512). Two rules make a computation
exact everywhere:

- every sum (a matrix product, a convolution, a pooling) adds integers held in float64, all of
  magnitude below 2⁵³, which float64 represents exactly, so every order of adding them gives
  the same integer (``to_grid`` puts values on such an integer grid, ``grid_weights`` chooses a
  layer's weight grid for which the bound holds for every input up to a stated limit);
- everything else is elementwise +, −, ×, ÷ or √, which IEEE 754 rounds correctly on every
  processor, or is built from them (``exp``, ``sigmoid``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

EXACT_LIMIT = 2.0 ** 52
"""float64 sums stay below this magnitude (one bit short of 2⁵³, where integers stop being
exact)."""
EXACT_LIMIT_FLOAT32 = 2.0 ** 24
"""float32 sums stay at most this magnitude (float32 holds every integer up to 2²⁴)."""


def to_grid(x: torch.Tensor, bits: int) -> torch.Tensor:
    """``x`` as integers of a grid of step 2⁻ᵇⁱᵗˢ, held in float64 (round half to even)."""
    return torch.round(x.double() * 2.0 ** bits)


def regrid(x: torch.Tensor, from_bits: int, to_bits: int) -> torch.Tensor:
    """Integers of grid 2⁻ᶠʳᵒᵐ as integers of grid 2⁻ᵗᵒ: a power-of-two scaling (exact) and one
    rounding."""
    return torch.round(x * 2.0 ** (to_bits - from_bits))


@dataclass(frozen=True)
class GridWeights:
    """A layer's weights and bias as integers for inputs of grid 2⁻``input_bits``: the
    layer's sums are integers of grid 2⁻``output_bits``, exact for every input up to the
    limit they were made for."""

    weight: torch.Tensor
    bias: torch.Tensor | None
    input_bits: int
    bits: int
    """the weights' grid, 2⁻ᵇⁱᵗˢ."""

    @property
    def output_bits(self) -> int:
        return self.input_bits + self.bits


def grid_weights(weight: torch.Tensor, bias: torch.Tensor | None, input_bits: int,
                 input_limit: float, limit: float = EXACT_LIMIT) -> GridWeights:
    """The finest weight grid for which every sum of products with inputs of magnitude at
    most ``input_limit`` (in grid units), plus the bias, stays below ``limit``."""
    weight = weight.detach().double()
    bias = None if bias is None else bias.detach().double()
    scale = weight.abs().flatten(1).sum(1).max().item()
    if scale == 0.0:  # a residual branch that starts as the identity
        return GridWeights(weight.clone(), None if bias is None else to_grid(bias, input_bits), input_bits, 0)
    bits = math.floor(math.log2(limit / input_limit / scale))
    while bits > -1000:
        w = to_grid(weight, bits)
        b = None if bias is None else to_grid(bias, input_bits + bits)
        bound = w.abs().flatten(1).sum(1) * input_limit + (0.0 if b is None else b.abs())
        if bound.max().item() < limit:
            return GridWeights(w, b, input_bits, bits)
        bits -= 1
    raise ValueError(f"weights of magnitude {scale:.3g} leave no exact grid for inputs up to {input_limit:.3g}")


def float32_parts(weight: torch.Tensor, input_limit: float, parts: int) -> list[GridWeights]:
    """``weight`` as a sum of ``parts`` integer weights on ever finer grids, each exact in a
    float32 sum of products with inputs of magnitude at most ``input_limit``: a float32
    convolution per part (several times faster than one in float64) gives exact integers,
    which float64 then joins (``join_parts``)."""
    out, rest = [], weight.detach().double()
    for _ in range(parts):
        if not rest.any():
            break
        grid = grid_weights(rest, None, 0, input_limit, EXACT_LIMIT_FLOAT32)
        out.append(GridWeights(grid.weight.float(), None, 0, grid.bits))
        rest = rest - grid.weight * 2.0 ** -grid.bits
    return out


def join_parts(sums: list[torch.Tensor], parts: list[GridWeights]) -> torch.Tensor:
    """The float64 integers, on the last part's grid, of the float32 sums of ``parts``."""
    finest = parts[-1].bits
    total = torch.zeros_like(sums[0], dtype=torch.float64)
    for partial, grid in zip(sums, parts):
        total += partial.double() * 2.0 ** (finest - grid.bits)
    return total


_LN2_HI = 6.93147180369123816490e-01  # ln 2 in two parts: n·_LN2_HI is exact for |n| < 2¹¹
_LN2_LO = 1.90821492927058770002e-10
_EXP_TERMS = 14  # Taylor terms of eʳ for |r| ≤ ln(2)/2: the first omitted is below 2⁻⁵⁸


def exp(x: np.ndarray) -> np.ndarray:
    """eˣ of float64 values from +, −, × and an exact power-of-two scaling, the same bits
    everywhere (relative error below 4·10⁻¹⁶ where eˣ is a normal number); over- and
    underflow as ``np.exp``."""
    x = np.clip(np.asarray(x, dtype=np.float64), -745.0, 709.0)
    n = np.rint(x / math.log(2.0))
    r = (x - n * _LN2_HI) - n * _LN2_LO
    poly = np.ones_like(r)
    for k in range(_EXP_TERMS, 0, -1):  # Horner on Σ rᵏ/k!
        poly = 1.0 + poly * r / k
    return np.ldexp(poly, n.astype(np.int64))


def sigmoid(x: np.ndarray) -> np.ndarray:
    """1 / (1 + e⁻ˣ) by ``exp``, the same bits everywhere."""
    return 1.0 / (1.0 + exp(-np.asarray(x, dtype=np.float64)))
