"""CMAC: Albus's cerebellar model articulation controller, hashed, as the thesis's feed-forward.

The thesis (section 7.2, Tables 7.1-7.2) uses a CMAC to learn the "unknown
dynamics" f and gives only its parameters: L = 150 layers, Q = 6 divisions,
a hash size (5000 for the base, 50000 for the MM), learning rate 0.2, decay
rate 0.001, 4 -> 2 and 10 -> 5 inputs -> outputs.  Its internals are the lab's
inference, not thesis text (sources.html#cmac-structure):

* each input is scaled to ``u_i = (x_i - low_i) / (high_i - low_i)`` and clipped
  to [0, 1] (a clipped sample is counted, never hidden: see ``clipped``);
* layer j shifts the grid by ``o_ij`` in [0, 1): ``p_ij = u_i (Q - 1) + o_ij``,
  cell ``c_ij = floor(p_ij)``, position in the cell ``h_ij = p_ij - c_ij``;
* the active cell of layer j has the hashed address
  ``a_j = j R + (sum_i H[i, j, c_ij]) mod R`` with ``R = hash_size // L``: each layer hashes into
  its own R rows of the memory (Albus's separate layer memories; one table shared by all layers
  puts the same load on each row on average but lets two active cells collide, and then every
  update needs a scatter-add, slow in the page's NumPy);
* its receptive field is ``g_j = prod_i 16 h_ij^2 (1 - h_ij)^2`` (spline, peak 1
  in the middle of the cell, continuous output) or ``g_j = 1`` (binary, Albus);
  the basis is ``phi_j = g_j / sum_k g_k`` when normalised, else ``g_j``;
* the output is ``f_hat = sum_j phi_j W[a_j]`` (eq. 7.21, ``f_hat = phi^T w_hat``).

Online adaptation (eq. 7.26/7.49 with the decay rate read as e-modification,
sources.html#decay-rate), once per control step for the L active cells (distinct rows):

    W[a_j] += learning_rate * (phi_j s - decay ||s|| W[a_j])

The learning rate is applied per control step (sources.html#learning-rate: Macnab-style
"beta dt" reading of Table 7.1's 0.2): it is the discrete form of
``w_hat_dot = Gamma phi s`` with Gamma = learning_rate / dt.  Offline
pre-training is normalised LMS on recorded pairs (sources.html#pretraining: "error training
method", section 4.3): ``W[a_j] += rate phi_j (y - f_hat) / sum_k phi_k^2``.

The offsets and hash table come from a seeded SplitMix64 generator written
with Python integers masked to 64 bits, so they are the same in CPython and in
Pyodide (wasm32), whatever the NumPy version; Python's ``hash()`` is never used.
"""
from __future__ import annotations

import copy
import json
import math
from collections import namedtuple

import numpy as np

MASK64 = (1 << 64) - 1
FIELDS = ("spline", "binary")

CmacConfig = namedtuple("CmacConfig", [
    "n_inputs", "n_outputs", "layers", "divisions", "hash_size", "learning_rate", "decay", "field",
    "normalised", "input_low", "input_high", "seed"])
CmacConfig.__doc__ = """A CMAC's parameters (see the module docstring).

n_inputs, n_outputs: sizes; layers L; divisions Q (cells per input per layer, >= 2);
hash_size: rows of the weight memory; learning_rate (per control step) and
decay (e-modification, 1/(unit of s)); field: "spline" or "binary"; normalised:
divide the basis by its sum; input_low, input_high: (n_inputs,) the ranges the
inputs are scaled from; seed: integer for the offsets and the hash table.
"""


def thesis_config(n_inputs, n_outputs, hash_size, input_low, input_high, **changes):
    """Table 7.1/7.2's parameters (L = 150, Q = 6, rate 0.2, decay 0.001) and the lab's defaults (sources.html#cmac-structure).

    The field (spline), normalisation (no) and seed (1) are lab choices the thesis does not state.
    """
    config = CmacConfig(n_inputs=n_inputs, n_outputs=n_outputs, layers=150, divisions=6, hash_size=hash_size,
                        learning_rate=0.2, decay=0.001, field="spline", normalised=False,
                        input_low=tuple(float(v) for v in input_low), input_high=tuple(float(v) for v in input_high),
                        seed=1)
    return check_config(config._replace(**changes))


def check_config(config):
    """The config with its ranges as float tuples; ValueError naming the field that is wrong."""
    for name, least in (("n_inputs", 1), ("n_outputs", 1), ("layers", 1), ("divisions", 2), ("hash_size", 1),
                        ("seed", 0)):
        value = getattr(config, name)
        if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < least:
            raise ValueError("cmac.{}: expected an integer >= {}, got {!r}".format(name, least, value))
    for name in ("learning_rate", "decay"):
        value = getattr(config, name)
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value >= 0):
            raise ValueError("cmac.{}: expected a finite number >= 0, got {!r}".format(name, value))
    if config.hash_size < config.layers:
        raise ValueError("cmac.hash_size: expected at least one row per layer ({}), got {}".format(
            config.layers, config.hash_size))
    if config.field not in FIELDS:
        raise ValueError("cmac.field: expected one of {}, got {!r}".format(", ".join(FIELDS), config.field))
    low = tuple(float(v) for v in config.input_low)
    high = tuple(float(v) for v in config.input_high)
    if len(low) != config.n_inputs or len(high) != config.n_inputs:
        raise ValueError("cmac.input_low/input_high: expected {} values each, got {} and {}".format(
            config.n_inputs, len(low), len(high)))
    for i, (lo, hi) in enumerate(zip(low, high)):
        if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            raise ValueError("cmac.input_high[{}]: must be finite and above input_low[{}] = {!r}, got {!r}".format(
                i, i, lo, hi))
    return config._replace(input_low=low, input_high=high, normalised=bool(config.normalised))


def splitmix64(state):
    """One step of SplitMix64: (next state, 64-bit output), both Python ints."""
    state = (state + 0x9E3779B97F4A7C15) & MASK64
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    return state, z ^ (z >> 31)


_TABLES = {}  # (n_inputs, layers, divisions, seed) -> tables: a page re-running a scenario reuses them


def tables(config):
    """The seeded offsets (n_inputs, L) in [0, 1) and hash table (n_inputs, L, Q) of int64 in [0, 2^31).

    Built once per (n_inputs, layers, divisions, seed) and shared, read-only.
    """
    key = (config.n_inputs, config.layers, config.divisions, config.seed)
    if key not in _TABLES:
        offsets, table = _build_tables(config)
        offsets.setflags(write=False)
        table.setflags(write=False)
        _TABLES[key] = (offsets, table)
    return _TABLES[key]


def _build_tables(config):
    n, layers, q = config.n_inputs, config.layers, config.divisions
    state = (config.seed * 0xD1B54A32D192ED03) & MASK64
    offsets = []
    for _ in range(n * layers):
        state, value = splitmix64(state)
        offsets.append((value >> 11) * (1.0 / (1 << 53)))
    entries = []
    for _ in range(n * layers * q):
        state, value = splitmix64(state)
        entries.append(value >> 33)
    return (np.array(offsets, dtype=float).reshape(n, layers),
            np.array(entries, dtype=np.int64).reshape(n, layers, q))


Activation = namedtuple("Activation", ["addresses", "basis", "clipped"])
Activation.__doc__ = """The active cells for one input: addresses (L,) ints, basis phi (L,), clipped: per input, a list of bools."""


class Cmac(object):
    """A CMAC with its tables and weight memory ``weights`` (hash_size, n_outputs).

    >>> net = Cmac(thesis_config(2, 1, 5000, [-1, -1], [1, 1]))
    >>> active = net.activate([0.2, -0.4])
    >>> net.output(active).shape
    (1,)
    """

    def __init__(self, config, weights=None):
        self.config = check_config(config)
        self.offsets, self.hash_table = tables(self.config)
        self._span_list = [high - low for low, high in zip(self.config.input_low, self.config.input_high)]
        self._ones = np.ones(self.config.layers)
        # layer j owns rows [j R, (j + 1) R) of the memory, R = hash_size // layers (Albus's separate layer
        # memories): the L active cells never share a row, so an update is one indexed write
        rows = self.config.hash_size // self.config.layers
        self._rows_per_layer = rows
        self._layer_start = np.arange(self.config.layers, dtype=np.intp) * rows
        # flat index of H[i, j, 0]: H[i, j, c] is at _cell_base[i, j] + c.  The table is kept modulo R:
        # (sum_i H) mod R = (sum_i (H mod R)) mod R, the sums stay below n R (exact in float64), and the
        # last mod is a lookup in _residue (a float mod per cell is slow in the bundled Pyodide)
        # (np.intp: on wasm32 NumPy indexes with int32; take() refuses int64 indices there)
        self._flat_hash = (self.hash_table.ravel() % rows).astype(float)
        self._residue = np.arange(self.config.n_inputs * rows, dtype=np.intp) % rows
        self._ones_inputs = np.ones(self.config.n_inputs)
        self._cell_base = ((np.arange(self.config.n_inputs)[:, None] * self.config.layers
                            + np.arange(self.config.layers)[None, :]) * self.config.divisions).astype(np.intp)
        self._column = np.empty((self.config.n_inputs, 1))  # scratch for the scaled input
        self._row = np.empty(self.config.n_outputs)  # scratch for rate * s
        shape = (self.config.hash_size, self.config.n_outputs)
        if weights is None:
            self.weights = np.zeros(shape)
        else:
            weights = np.array(weights, dtype=float)
            if weights.shape != shape:
                raise ValueError("weights: expected shape {}, got {}".format(shape, weights.shape))
            self.weights = weights

    def activate(self, x):
        """The active cells and basis at input ``x`` (n_inputs,); see the module docstring.

        (Written for the NumPy of the bundled Pyodide, where each call on a small array costs
        microseconds: the per-input scaling is plain Python, the per-layer work whole rows.)
        """
        config = self.config
        scale = config.divisions - 1
        u, clipped = [], []
        for value, low, span in zip(x, config.input_low, self._span_list):
            ui = (float(value) - low) / span
            clipped.append(ui < 0.0 or ui > 1.0)
            u.append(0.0 if ui < 0.0 else 1.0 if ui > 1.0 else ui)
        # (in the bundled Pyodide's NumPy every call costs microseconds: flat arrays, ufunc reduces, dots)
        column = self._column
        column[:, 0] = [v * scale for v in u]  # (filling a scratch array is faster than np.array(list))
        position = self.offsets + column
        cell = position.astype(np.intp)  # floor: position >= 0
        # sum over the inputs of H[i, j, c_ij] mod R as one product with ones (exact integers in float64)
        total = np.dot(self._ones_inputs, self._flat_hash.take(self._cell_base + cell))
        addresses = self._residue.take(total.astype(np.intp)) + self._layer_start
        if config.field == "spline":
            h = position - cell
            g = np.multiply.reduce(h - h * h, axis=0)
            g = g * g
            if not config.normalised:  # prod_i 16 h^2 (1 - h)^2; the factor cancels when normalised
                g *= 16.0 ** config.n_inputs
        else:
            g = self._ones
        if config.normalised:
            total_g = float(g.sum())
            # the sum is 0 only if every layer's cell edge falls exactly on x (measure zero): share equally
            g = g / total_g if total_g > 0.0 else self._ones / config.layers
        return Activation(addresses, g, clipped)

    def active_rows(self, activation):
        """The weight rows of the active cells, W[a_j]: (L, n_outputs), a copy."""
        return self.weights.take(activation.addresses, axis=0)

    def output(self, activation, rows=None):
        """``f_hat = sum_j phi_j W[a_j]``: (n_outputs,).

        rows: :meth:`active_rows` of this activation when the caller has them (saves a gather).
        """
        if rows is None:
            rows = self.active_rows(activation)
        return np.dot(activation.basis, rows)

    def adapt(self, activation, s, rows=None):
        """One online step: ``W[a_j] += rate (phi_j s - decay ||s|| W[a_j])``.

        rows: :meth:`active_rows` taken since the last change of the weights (as for :meth:`output`);
        the L rows are distinct (see ``__init__``), so the update is one indexed write.
        """
        config = self.config
        s = [float(v) for v in s]
        if rows is None:
            rows = self.active_rows(activation)
        row = self._row
        row[:] = [config.learning_rate * v for v in s]
        change = activation.basis.reshape(-1, 1) * row
        if config.decay:
            leak = config.learning_rate * config.decay * math.sqrt(sum(v * v for v in s))
            self.weights[activation.addresses] = rows * (1.0 - leak) + change
        else:
            self.weights[activation.addresses] = rows + change

    def activate_batch(self, inputs):
        """:meth:`activate` for many inputs (N, n_inputs) at once: addresses (N, L), basis (N, L), clipped (N, n)."""
        config = self.config
        low = np.array(config.input_low)
        u = (np.asarray(inputs, dtype=float) - low) / np.array(self._span_list)
        clipped = (u < 0.0) | (u > 1.0)
        u = np.minimum(np.maximum(u, 0.0), 1.0)
        position = self.offsets[np.newaxis] + u[:, :, np.newaxis] * (config.divisions - 1)
        cell = position.astype(np.intp)
        total = np.einsum("i,nij->nj", self._ones_inputs, self._flat_hash.take(self._cell_base[np.newaxis] + cell))
        addresses = (total % self._rows_per_layer).astype(np.intp) + self._layer_start
        if config.field == "spline":
            h = position - cell
            g = np.prod(h - h * h, axis=1)
            g = (16.0 ** config.n_inputs) * g * g
        else:
            g = np.ones(addresses.shape)
        if config.normalised:
            sums = g.sum(axis=1, keepdims=True)
            g = np.where(sums > 0.0, g / np.where(sums > 0.0, sums, 1.0), 1.0 / config.layers)
        return addresses, g, clipped

    def output_batch(self, addresses, basis):
        """:meth:`output` for the activations of :meth:`activate_batch`: (N, n_outputs)."""
        return np.einsum("nl,nlo->no", basis, self.weights[addresses])

    def train_offline(self, inputs, targets, epochs=1, rate=None, shuffle_seed=None):
        """Normalised LMS over recorded pairs: ``W[a_j] += rate phi_j (y - f_hat) / sum_k phi_k^2``.

        inputs (N, n_inputs), targets (N, n_outputs); rate defaults to the learning rate.  The
        pairs are visited one by one in each epoch (shuffled when ``shuffle_seed`` is given).
        Returns the RMS output error over the samples after each epoch, a list.
        """
        inputs = np.asarray(inputs, dtype=float)
        targets = np.asarray(targets, dtype=float)
        if inputs.ndim != 2 or inputs.shape[1] != self.config.n_inputs:
            raise ValueError("inputs: expected shape (N, {}), got {}".format(self.config.n_inputs, inputs.shape))
        if targets.shape != (len(inputs), self.config.n_outputs):
            raise ValueError("targets: expected shape ({}, {}), got {}".format(
                len(inputs), self.config.n_outputs, targets.shape))
        rate = self.config.learning_rate if rate is None else float(rate)
        addresses, basis, _ = self.activate_batch(inputs)
        norms = np.einsum("nl,nl->n", basis, basis)
        steps = np.where(norms > 0.0, rate / np.where(norms > 0.0, norms, 1.0), 0.0)
        order = np.arange(len(inputs))
        shuffler = np.random.RandomState(shuffle_seed) if shuffle_seed is not None else None
        weights = self.weights
        history = []
        for _ in range(int(epochs)):
            if shuffler is not None:
                shuffler.shuffle(order)
            for k in order.tolist():
                rows, phi = addresses[k], basis[k]
                error = targets[k] - np.dot(phi, weights.take(rows, axis=0))
                weights[rows] += (steps[k] * phi).reshape(-1, 1) * error
            history.append(self._rms(addresses, basis, targets))
        return history

    def _rms(self, addresses, basis, targets):
        return float(np.sqrt(np.mean((self.output_batch(addresses, basis) - targets) ** 2)))

    def rms_error(self, inputs, targets):
        """RMS of ``f_hat(x) - y`` over the pairs, all outputs together."""
        addresses, basis, _ = self.activate_batch(inputs)
        return self._rms(addresses, basis, np.asarray(targets, dtype=float))

    def clone(self):
        """A copy with its own weights (the tables are shared: they never change)."""
        twin = copy.copy(self)
        twin.weights = self.weights.copy()
        return twin

    def weight_norm(self):
        """Frobenius norm of the weight memory."""
        flat = self.weights.ravel()
        return math.sqrt(float(np.dot(flat, flat)))  # (one pass, no temporary copy of the memory)

    def save(self, file):
        """Write the config and weights as an .npz file (a path or a binary file object)."""
        meta = json.dumps(self.config._asdict())
        np.savez_compressed(file, weights=self.weights, config=np.array(meta))

    @classmethod
    def load(cls, file):
        """A Cmac from :meth:`save`'s file; the tables are rebuilt from the seed."""
        with np.load(file) as data:
            fields = json.loads(str(data["config"]))
            fields["input_low"], fields["input_high"] = tuple(fields["input_low"]), tuple(fields["input_high"])
            return cls(CmacConfig(**fields), data["weights"])
