"""Exercise: CMAC addressing and the update rule (thesis eqs. 7.21 and 7.26, Table 7.1).

Complete the six functions.  Arrays arrive as NumPy arrays (integer tables as integer arrays),
other arguments as lists and numbers; return NumPy arrays or lists.  You may use math and numpy.
Shapes: n = number of inputs, L = number of layers, Q = divisions, n_out = number of outputs.
"""
import math

import numpy as np


def quantise(x, input_low, input_high, divisions, offsets):
    """[cells, fractions]: the active cell c_ij and the position h_ij in it, for input i in layer j.

    x, input_low, input_high: (n,) the input chi and its range;  divisions: Q;  offsets: (n, L), in [0, 1).
        u_i  = (chi_i - low_i) / (high_i - low_i), clipped to [0, 1]
        p_ij = u_i (Q - 1) + offsets[i, j]
        c_ij = floor(p_ij)  (an integer, 0 .. Q - 1),   h_ij = p_ij - c_ij  (in [0, 1))
    Returns two (n, L) arrays: cells (integers) and fractions.
    """
    raise NotImplementedError


def spline_field(fractions):
    """(L,) basis values xi_j = prod_i (const h_ij^2 (1 - h_ij)^2) from the (n, L) fractions h_ij.

    const: the constant that makes each factor's peak exactly 1 (work it out).
    """
    raise NotImplementedError


def cell_addresses(cells, hash_table, hash_size):
    """(L,) integer addresses a_j = j N_L + (sum_i hash_table[i, j, cells[i, j]]) mod N_L, N_L = hash_size // L.

    cells: (n, L) integers;  hash_table: (n, L, Q) integers;  hash_size: N, the rows of the weight memory.
    """
    raise NotImplementedError


def cmac_output(rows, basis):
    """(n_out,) output f_hat = sum_j xi_j W[a_j], from the active rows W[a_j] (L, n_out) and the basis (L,)."""
    raise NotImplementedError


def update_rows(rows, basis, s, learning_rate, decay):
    """(L, n_out) active rows after one step: W[a_j] + learning_rate (xi_j s - decay ||s|| W[a_j]).

    rows: (L, n_out) the active rows W[a_j];  basis: (L,) xi_j;  s: (n_out,) the sliding variable
    (or the output error); learning_rate: per step; decay: the e-modification rate.
    Return new rows; do not change the argument in place.
    """
    raise NotImplementedError


def persistent_rows(basis, s, decay):
    """(L, n_out) rows W[a_j] that one more update_rows with this basis, s and decay leaves unchanged.

    basis: (L,) xi_j of the input;  s: (n_out,), constant and not zero;  decay sigma_e > 0.
    """
    raise NotImplementedError
