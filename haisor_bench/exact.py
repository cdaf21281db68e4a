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
  processor, or is built from them (``exp``, ``sigmoid``, ``tanh``, ``sin_cos``, ``arctan2``,
  ``log_scalar``, ``solve``), and reductions that are not of integers add in one fixed
  association (``tree_sum``) or are correctly rounded (``math.fsum``: ``dot``, ``norm``,
  ``normalized``).

``ExactOps`` applies the rules to a network's linear and convolution layers, layer and group
norms, sums by index, attention and pre-norm transformer layers; ``FloatOps`` is the same
interface as torch computes it, for training. The ``*_scalar`` functions are numba kernels,
callable from other kernels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch
from numba import njit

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
    given = np.asarray(x, dtype=np.float64)
    x = np.nan_to_num(np.clip(given, -746.0, 710.0))
    n = np.rint(x / math.log(2.0))
    r = (x - n * _LN2_HI) - n * _LN2_LO
    poly = np.ones_like(r)
    for k in range(_EXP_TERMS, 0, -1):  # Horner on Σ rᵏ/k!
        poly = 1.0 + poly * r / k
    out = np.ldexp(poly, n.astype(np.int64))
    out = np.where(given < -746.0, 0.0, np.where(given > 710.0, np.inf, out))
    return np.where(np.isnan(given), given, out)


def sigmoid(x: np.ndarray) -> np.ndarray:
    """1 / (1 + e⁻ˣ) by ``exp``, the same bits everywhere."""
    return 1.0 / (1.0 + exp(-np.asarray(x, dtype=np.float64)))


def tree_sum(x: torch.Tensor) -> torch.Tensor:
    """The sum over the last dimension in one fixed association (halves added elementwise,
    an odd last column carried), the same bits on every processor; a reduction kernel's
    association follows the vector width."""
    while x.shape[-1] > 1:
        half = x.shape[-1] // 2
        pairs = x[..., :half] + x[..., half:2 * half]
        x = torch.cat([pairs, x[..., 2 * half:]], dim=-1) if x.shape[-1] % 2 else pairs
    return x[..., 0]


class FloatOps:
    """The network operations as torch computes them: for training, and for inference where
    the last bits may follow the processor."""

    @staticmethod
    def linear(layer: torch.nn.Linear, x: torch.Tensor) -> torch.Tensor:
        return layer(x)

    @staticmethod
    def layer_norm(layer: torch.nn.LayerNorm, x: torch.Tensor) -> torch.Tensor:
        return layer(x)

    @staticmethod
    def index_sum(x: torch.Tensor, index: torch.Tensor, size: int) -> torch.Tensor:
        """Rows of ``x`` summed into ``size`` rows by ``index`` (as PyG's ``scatter`` sums)."""
        spread = index.view(-1, *([1] * (x.dim() - 1))).expand_as(x)
        return x.new_zeros((size, *x.shape[1:])).scatter_add_(0, spread, x)

    def index_mean(self, x: torch.Tensor, index: torch.Tensor, size: int) -> torch.Tensor:
        """Their means, an empty row 0 (as PyG's ``scatter`` averages)."""
        count = torch.zeros(size, dtype=x.dtype).scatter_add_(0, index, torch.ones(index.size(0), dtype=x.dtype))
        return self.index_sum(x, index, size) / count.clamp(min=1).view(-1, *([1] * (x.dim() - 1)))

    @staticmethod
    def mean_last(x: torch.Tensor) -> torch.Tensor:
        return x.mean(dim=-1)

    def sequential(self, module: torch.nn.Sequential, x: torch.Tensor) -> torch.Tensor:
        return module(x)

    @staticmethod
    def sin_cos(x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return x.sin(), x.cos()

    @staticmethod
    def embedding(layer: torch.nn.Embedding, index: torch.Tensor) -> torch.Tensor:
        return layer(index)

    @staticmethod
    def transformer_encoder(encoder: torch.nn.TransformerEncoder, x: torch.Tensor,
                            padding: torch.Tensor) -> torch.Tensor:
        """``encoder`` over tokens ``x`` (B, T, d), ``padding`` (B, T) true where a token is
        absent."""
        return encoder(x, src_key_padding_mask=padding)


class ExactOps(FloatOps):
    """The same operations with results that are the same bits on every processor and at
    every thread count, in float64: a linear layer's inputs on the grid 2⁻ᵇⁱᵗˢ (clipped to
    ±``limit``) and its weights on the finest grid that keeps its sums exact; rows summed by
    index on the same grid; layer norms and means by ``tree_sum``. Outputs differ from
    ``FloatOps``' by about 10⁻⁵ of their scale."""

    def __init__(self, bits: int = 16, limit: float = 2.0 ** 8):
        self.bits, self.limit = bits, limit
        self._grids: dict[object, tuple[tuple[int, int], GridWeights]] = {}

    def _on_grid(self, x: torch.Tensor) -> torch.Tensor:
        bound = self.limit * 2.0 ** self.bits
        return to_grid(x, self.bits).clamp_(-bound, bound)

    def linear(self, layer: torch.nn.Linear, x: torch.Tensor) -> torch.Tensor:
        grid = self._grid(layer, layer.weight, layer.bias, self.limit * 2.0 ** self.bits)
        acc = torch.nn.functional.linear(self._on_grid(x), grid.weight, grid.bias)
        return acc * 2.0 ** -grid.output_bits

    @staticmethod
    def layer_norm(layer: torch.nn.LayerNorm, x: torch.Tensor) -> torch.Tensor:
        n = x.shape[-1]
        centred = x - (tree_sum(x) / n)[..., None]
        variance = tree_sum(centred * centred) / n
        normed = centred / torch.sqrt(variance + layer.eps)[..., None]
        return normed * layer.weight.double() + layer.bias.double()

    def index_sum(self, x: torch.Tensor, index: torch.Tensor, size: int) -> torch.Tensor:
        on_grid = self._on_grid(x)  # integers: their sum is exact in any order
        return FloatOps.index_sum(on_grid, index, size) * 2.0 ** -self.bits

    @staticmethod
    def mean_last(x: torch.Tensor) -> torch.Tensor:
        return tree_sum(x) / x.shape[-1]

    def _grid(self, key: object, weight: torch.Tensor, bias: torch.Tensor | None, input_limit: float) -> GridWeights:
        # Made once per version of the weights (a training updates them in place).
        version = (weight._version, -1 if bias is None else bias._version)
        cached = self._grids.get(key)
        if cached is None or cached[0] != version:
            cached = self._grids[key] = version, grid_weights(weight, bias, self.bits, input_limit)
        return cached[1]

    def products(self, a: torch.Tensor, b: torch.Tensor, a_limit: float, bits: int = 14) -> torch.Tensor:
        """``a @ b`` of two activations on the grid 2⁻ᵇⁱᵗˢ (``a`` clipped to ±``a_limit``, ``b``
        to ±``limit``): their integer products summed exactly."""
        a_bound, b_bound = a_limit * 2.0 ** bits, self.limit * 2.0 ** bits
        if a_bound * b_bound * a.shape[-1] >= EXACT_LIMIT:
            raise ValueError(f"products of {a.shape[-1]} terms on the grid 2^-{bits} leave the exact range")
        a_int = to_grid(a, bits).clamp_(-a_bound, a_bound)
        b_int = to_grid(b, bits).clamp_(-b_bound, b_bound)
        return (a_int @ b_int) * 2.0 ** (-2 * bits)

    def sequential(self, module: torch.nn.Sequential, x: torch.Tensor) -> torch.Tensor:
        for layer in module:
            if isinstance(layer, torch.nn.Linear):
                x = self.linear(layer, x)
            elif isinstance(layer, torch.nn.LayerNorm):
                x = self.layer_norm(layer, x)
            elif isinstance(layer, torch.nn.GroupNorm):
                x = self.group_norm(layer, x)
            elif isinstance(layer, torch.nn.Conv2d):
                x = self.conv2d(layer, x)
            elif isinstance(layer, torch.nn.ReLU):
                x = torch.relu(x)
            else:
                raise TypeError(f"no exact form of {type(layer).__name__}")
        return x

    def conv2d(self, layer: torch.nn.Conv2d, x: torch.Tensor) -> torch.Tensor:
        grid = self._grid(layer, layer.weight, layer.bias, self.limit * 2.0 ** self.bits)
        acc = torch.nn.functional.conv2d(self._on_grid(x), grid.weight, grid.bias, layer.stride, layer.padding,
                                         layer.dilation, layer.groups)
        return acc * 2.0 ** -grid.output_bits

    @staticmethod
    def group_norm(layer: torch.nn.GroupNorm, x: torch.Tensor) -> torch.Tensor:
        b, c = x.shape[:2]
        groups = x.reshape(b, layer.num_groups, -1)
        n = groups.shape[-1]
        centred = groups - (tree_sum(groups) / n)[..., None]
        variance = tree_sum(centred * centred) / n
        normed = (centred / torch.sqrt(variance + layer.eps)[..., None]).reshape(x.shape)
        shape = (1, c) + (1,) * (x.dim() - 2)
        return normed * layer.weight.double().view(shape) + layer.bias.double().view(shape)

    @staticmethod
    def sin_cos(x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        sin, cos = sin_cos(x.detach().double().numpy())
        return torch.from_numpy(sin), torch.from_numpy(cos)

    @staticmethod
    def embedding(layer: torch.nn.Embedding, index: torch.Tensor) -> torch.Tensor:
        return torch.nn.functional.embedding(index, layer.weight.double())

    def attention(self, mha: torch.nn.MultiheadAttention, x: torch.Tensor, padding: torch.Tensor) -> torch.Tensor:
        """Self-attention of ``mha`` (batch first, one in-projection) with exact products and
        softmax: scores and weighted values as integer sums, ``exp`` and ``tree_sum``."""
        b, t, d = x.shape
        heads = mha.num_heads
        qkv = self.linear_of(mha, mha.in_proj_weight, mha.in_proj_bias, x)
        q, k, v = (part.reshape(b, t, heads, d // heads).transpose(1, 2) for part in qkv.split(d, dim=-1))
        scores = self.products(q, k.transpose(-1, -2), self.limit) / math.sqrt(d // heads)
        scores = scores.masked_fill(padding[:, None, None, :], -math.inf)
        shifted = (scores - scores.amax(dim=-1, keepdim=True)).numpy()
        weights = torch.from_numpy(exp(shifted))
        weights = weights / tree_sum(weights)[..., None]
        mixed = self.products(weights, v, 1.0).transpose(1, 2).reshape(b, t, d)
        return self.linear(mha.out_proj, mixed)

    def linear_of(self, key: object, weight: torch.Tensor, bias: torch.Tensor | None,
                  x: torch.Tensor) -> torch.Tensor:
        """A linear map given by its tensors (an attention's in-projection)."""
        grid = self._grid(key, weight, bias, self.limit * 2.0 ** self.bits)
        return torch.nn.functional.linear(self._on_grid(x), grid.weight, grid.bias) * 2.0 ** -grid.output_bits

    def transformer_encoder(self, encoder: torch.nn.TransformerEncoder, x: torch.Tensor,
                            padding: torch.Tensor) -> torch.Tensor:
        """Pre-norm layers with ReLU (``norm_first=True``, the default activation), in eval mode."""
        x = x.double()
        for layer in encoder.layers:
            if not layer.norm_first or layer.activation_relu_or_gelu != 1:
                raise TypeError("exact inference knows pre-norm transformer layers with ReLU")
            x = x + self.attention(layer.self_attn, self.layer_norm(layer.norm1, x), padding)
            hidden = torch.relu(self.linear(layer.linear1, self.layer_norm(layer.norm2, x)))
            x = x + self.linear(layer.linear2, hidden)
        return x if encoder.norm is None else self.layer_norm(encoder.norm, x)


FLOAT_OPS = FloatOps()


# π/2 in three parts of 33 significant bits: k · part is exact for |k| < 2²⁰, so the reduced
# argument carries no rounding of the reduction's products.
_PIO2_1 = 1.57079632673412561417e+00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_3 = 2.02226624871116645580e-21
_SIN = tuple((-1) ** k / math.factorial(2 * k + 1) for k in range(10))  # Taylor: error below 2⁻⁶⁰ for |r| ≤ π/4
_COS = tuple((-1) ** k / math.factorial(2 * k) for k in range(11))


@njit(cache=True)
def sin_cos_scalar(x: float) -> tuple[float, float]:
    """(sin x, cos x) of one float, for numba kernels and ``sin_cos``: the angle reduced by
    π/2 (three parts), Taylor polynomials on [−π/4, π/4], the quadrant's signs."""
    k = np.rint(x * (2.0 / math.pi))
    r = ((x - k * _PIO2_1) - k * _PIO2_2) - k * _PIO2_3
    z = r * r
    s = _SIN[len(_SIN) - 1]
    for i in range(len(_SIN) - 2, -1, -1):
        s = s * z + _SIN[i]
    c = _COS[len(_COS) - 1]
    for i in range(len(_COS) - 2, -1, -1):
        c = c * z + _COS[i]
    s = r * s
    quadrant = np.int64(k) & 3
    if quadrant == 0:
        return s, c
    if quadrant == 1:
        return c, -s
    if quadrant == 2:
        return -s, -c
    return -c, s


@njit(cache=True)
def _sin_cos_many(x: np.ndarray, sin: np.ndarray, cos: np.ndarray) -> None:
    for i in range(x.size):
        sin[i], cos[i] = sin_cos_scalar(x[i])


def sin_cos(x) -> tuple[np.ndarray, np.ndarray]:
    """(sin x, cos x) of float64 values from +, −, × and a rounding, the same bits everywhere
    (absolute error below 2·10⁻¹⁶ for |x| < 10⁵; numpy's own differ in the last bit between
    processors: Intel's SVML on AVX-512, the C library elsewhere): ``sin_cos_scalar`` on
    every element."""
    if np.ndim(x) == 0:
        s, c = sin_cos_scalar(float(x))
        return np.float64(s), np.float64(c)
    x = np.asarray(x, dtype=np.float64)
    flat = np.ascontiguousarray(x).ravel()
    sin, cos = np.empty_like(flat), np.empty_like(flat)
    _sin_cos_many(flat, sin, cos)
    return sin.reshape(x.shape), cos.reshape(x.shape)


_ATAN = tuple((-1) ** k / (2 * k + 1) for k in range(14))  # |t| ≤ tan(π/16): error below 2⁻⁶⁰


@njit(cache=True)
def arctan2_scalar(y: float, x: float) -> float:
    """atan2(y, x) from +, −, ×, ÷ and √, the same bits everywhere (error a few ulp;
    atan2(±0, ±0) and the signs of zeros as ``math.atan2``'s)."""
    ay, ax = abs(y), abs(x)
    swap = ay > ax
    if swap:
        t = ax / ay
    elif ax > 0.0:
        t = ay / ax
    else:
        t = 0.0
    for _ in range(2):  # atan t = 2 atan(t / (1 + √(1 + t²))): t ≤ tan(π/16) after two halvings
        t = t / (1.0 + np.sqrt(1.0 + t * t))
    z = t * t
    acc = _ATAN[len(_ATAN) - 1]
    for i in range(len(_ATAN) - 2, -1, -1):
        acc = acc * z + _ATAN[i]
    angle = 4.0 * (t * acc)  # atan of the first octant's ratio
    if swap:
        angle = math.pi / 2 - angle
    if x < 0.0:
        angle = math.pi - angle
    if np.signbit(x) and ay == 0.0:
        angle = math.pi
    return -angle if np.signbit(y) else angle


@njit(cache=True)
def _arctan2_many(y: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    for i in range(out.size):
        out[i] = arctan2_scalar(y[i], x[i])


def arctan2(y, x) -> np.ndarray:
    """``arctan2_scalar`` elementwise, broadcast as ``np.arctan2``."""
    if np.ndim(y) == 0 and np.ndim(x) == 0:
        return np.float64(arctan2_scalar(float(y), float(x)))
    y, x = np.broadcast_arrays(np.asarray(y, dtype=np.float64), np.asarray(x, dtype=np.float64))
    out = np.empty(y.shape)
    _arctan2_many(np.ascontiguousarray(y).ravel(), np.ascontiguousarray(x).ravel(), out.reshape(-1))
    return out


_ATANH = tuple(1.0 / (2 * k + 1) for k in range(12))  # |s| ≤ 3 − 2√2: error below 2⁻⁶⁰


@njit(cache=True)
def log_scalar(x: float) -> float:
    """ln x from +, −, ×, ÷ and an exact split into mantissa and exponent, the same bits
    everywhere (error a few ulp; ln 0 = −∞, NaN below 0)."""
    if not x > 0.0:
        return -np.inf if x == 0.0 else np.nan
    if x == np.inf:
        return x
    m, e = math.frexp(x)  # x = m · 2ᵉ, m in [1/2, 1)
    if m < 0.7071067811865476:
        m, e = 2.0 * m, e - 1
    s = (m - 1.0) / (m + 1.0)  # ln m = 2 atanh s
    z = s * s
    acc = _ATANH[len(_ATANH) - 1]
    for i in range(len(_ATANH) - 2, -1, -1):
        acc = acc * z + _ATANH[i]
    return e * _LN2_HI + (e * _LN2_LO + 2.0 * s * acc)


def tanh(x) -> np.ndarray:
    """tanh x by ``exp``, the same bits everywhere."""
    x = np.asarray(x, dtype=np.float64)
    e = exp(-2.0 * np.abs(x))
    return np.copysign((1.0 - e) / (1.0 + e), x)


def normalized(weights: np.ndarray) -> np.ndarray:
    """``weights`` / their sum along the last axis, the sum correctly rounded (``math.fsum``),
    so the same bits whatever a reduction kernel's association."""
    weights = np.asarray(weights, dtype=np.float64)
    totals = np.array([math.fsum(row) for row in weights.reshape(-1, weights.shape[-1])])
    return weights / totals.reshape(weights.shape[:-1] + (1,))


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a x = b for a small square ``a``, by Gaussian elimination with partial pivoting
    in a fixed order of elementwise operations: the same bits everywhere, where LAPACK's
    blocked kernels follow the processor."""
    a = np.array(a, dtype=np.float64)
    x = np.array(b, dtype=np.float64)
    n = len(a)
    for col in range(n):
        pivot = col + int(np.argmax(np.abs(a[col:, col])))
        if a[pivot, col] == 0.0:
            raise np.linalg.LinAlgError("singular matrix")
        a[[col, pivot]], x[[col, pivot]] = a[[pivot, col]], x[[pivot, col]]
        factors = a[col + 1:, col] / a[col, col]
        a[col + 1:] -= factors[:, None] * a[col]
        x[col + 1:] -= factors * x[col]
    for row in range(n - 1, -1, -1):
        rest = a[row, row + 1:] * x[row + 1:]
        x[row] = (x[row] - math.fsum(rest)) / a[row, row]
    return x


def dot(a, b) -> float:
    """a · b of two small vectors, correctly rounded (``math.fsum``): numpy's calls BLAS,
    whose kernels follow the processor."""
    return math.fsum(np.multiply(np.ravel(a), np.ravel(b)).tolist())


def norm(a) -> float:
    """The Euclidean length of a small vector from ``dot``, the same bits everywhere."""
    return math.sqrt(dot(a, a))


def matmul(a, b) -> np.ndarray:
    """a @ b of small matrices (or a matrix and a vector, either side) with the products
    summed in one order by elementwise numpy: BLAS kernels follow the processor."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if b.ndim == 1:
        return (a * b).sum(axis=-1) if a.ndim > 1 else math.fsum((a * b).tolist())
    if a.ndim == 1:
        return (a[:, None] * b).sum(axis=0)
    return (a[..., :, :, None] * b[..., None, :, :]).sum(axis=-2)
