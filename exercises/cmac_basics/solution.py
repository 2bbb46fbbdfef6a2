"""Reference solution: CMAC addressing and the e-modified update (sources.html#cmac-structure)."""
import numpy as np


def quantise(x, input_low, input_high, divisions, offsets):
    low, high = np.asarray(input_low, dtype=float), np.asarray(input_high, dtype=float)
    u = np.clip((np.asarray(x, dtype=float) - low) / (high - low), 0.0, 1.0)
    position = u[:, np.newaxis] * (divisions - 1) + np.asarray(offsets, dtype=float)
    cells = np.floor(position)
    return [cells.astype(int), position - cells]


def spline_field(fractions):
    h = np.asarray(fractions, dtype=float)
    return np.prod(16.0 * h * h * (1.0 - h) ** 2, axis=0)


def cell_addresses(cells, hash_table, hash_size):
    table = np.asarray(hash_table)
    cells = np.asarray(cells, dtype=int)
    n, layers = cells.shape
    rows_per_layer = hash_size // layers
    addresses = []
    for j in range(layers):
        total = sum(int(table[i, j, cells[i, j]]) for i in range(n))
        addresses.append(j * rows_per_layer + total % rows_per_layer)
    return addresses


def cmac_output(rows, basis):
    return np.dot(np.asarray(basis, dtype=float), np.asarray(rows, dtype=float))


def update_rows(rows, basis, s, learning_rate, decay):
    rows = np.asarray(rows, dtype=float)
    s = np.asarray(s, dtype=float)
    phi = np.asarray(basis, dtype=float)[:, np.newaxis]
    return rows + learning_rate * (phi * s - decay * np.linalg.norm(s) * rows)


def persistent_rows(basis, s, decay):
    # the update leaves W[a_j] unchanged when xi_j s = decay ||s|| W[a_j]; the learning rate drops out
    s = np.asarray(s, dtype=float)
    return np.asarray(basis, dtype=float)[:, np.newaxis] * s / (decay * np.linalg.norm(s))
