"""Communication graphs and delayed velocity consensus (paper 2's eq. 61 and its graph preliminaries; lab issue 13).

**The graph.** N robots; ``adjacency[i][j] = w_ij > 0`` when robot i RECEIVES from robot j (an edge j -> i:
information flows from j to i), 0 otherwise, no self-loops.  In-degree ``d_i = sum_j w_ij``; Laplacian
``L = D - A`` (rows sum to zero).  Paper 2's topology 1 is the directed ring of three with
``L = [[1, 0, -1], [-1, 1, 0], [0, -1, 1]]``: robot 1 hears robot 3, robot 2 hears 1, robot 3 hears 2
(:func:`mmlab.scenarios.graph.topology` ``"ring"``: robot i hears robot i - 1).

**When consensus can be reached.** Velocity consensus drives every robot towards what it hears.  The robots
agree in the end if and only if the graph has a directed spanning tree: some robot (a root) from which
information reaches every other one.  Strong connectivity (every robot reaches every other; paper 2's
Theorem 2 assumes it) is enough but not needed: with a spanning tree that is not strongly connected (a
directed line) everyone ends at the roots' velocity.  Without a spanning tree two groups never hear of each
other and no law on this graph can make them agree.  The scenario format refuses such a graph and says which
robots cannot be reached from which (:mod:`mmlab.scenarios.graph`, where the graphs' reachability lives: the
file format checks it, and the laws here need only the weights).

**The law** (paper 2 eq. 61, with a gain; :func:`consensus_acceleration`)::

    u_i = k_c sum_j (w_ij / d_i) (V_j(t - T_d) - V_i(t))

V_i the velocity of robot i's look-ahead point [m/s], T_d the channel's delay [s], k_c [1/s] (paper 2 writes
no gain: k_c = 1/s).  Its fixed points are the states in which every robot moves at one common velocity:
which one is set by the initial velocities (for a balanced graph their average), **not** by any reference.
The pinned variant (:func:`pinned_acceleration`) adds ``k_pin (V_ref - V_i)`` for the robots that know the
reference velocity: then the common velocity is the reference's.

Plain lists of floats: these run once per control step and robot.
"""
from __future__ import annotations

import math

def in_degrees(adjacency):
    """d_i = sum_j w_ij: how much robot i hears."""
    return [sum(row) for row in adjacency]


def laplacian(adjacency):
    """L = D - A (lists of floats), rows summing to zero.

        >>> laplacian([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])      # paper 2's topology 1
        [[1.0, 0.0, -1.0], [-1.0, 1.0, 0.0], [0.0, -1.0, 1.0]]
    """
    degrees = in_degrees(adjacency)
    return [[(degrees[i] if i == j else 0.0) - adjacency[i][j] for j in range(len(adjacency))]
            for i in range(len(adjacency))]


def consensus_acceleration(own_velocity, heard_velocities, weights, gain):
    """Paper 2's eq. 61 for one robot: ``gain sum_j (w_ij / d_i) (V_j(t - T_d) - V_i(t))`` [m/s^2], a tuple.

    ``own_velocity`` V_i(t) (2 floats) [m/s]; ``heard_velocities`` the neighbours' delayed V_j (one pair each);
    ``weights`` their w_ij (> 0); ``gain`` k_c [1/s].  A robot that hears no one gets (0, 0).

        >>> consensus_acceleration((1.0, 0.0), [(0.0, 0.0), (0.0, 2.0)], [1.0, 1.0], 2.0)
        (-2.0, 2.0)
    """
    degree = sum(weights)
    if degree <= 0.0:
        return (0.0, 0.0)
    ax = ay = 0.0
    for (vx, vy), w in zip(heard_velocities, weights):
        ax += w * (vx - own_velocity[0])
        ay += w * (vy - own_velocity[1])
    k = gain / degree
    return (k * ax, k * ay)


def pinned_acceleration(own_velocity, reference_velocity, pin_gain):
    """The pinning term ``pin_gain (V_ref - V_i)`` [m/s^2] a robot that knows the reference adds to eq. 61."""
    return (pin_gain * (reference_velocity[0] - own_velocity[0]), pin_gain * (reference_velocity[1] - own_velocity[1]))


def velocity_disagreement(velocities):
    """max_i |V_i - mean V| [m/s] over robots (a list of pairs): how far the team is from consensus."""
    n = len(velocities)
    mx = sum(v[0] for v in velocities) / n
    my = sum(v[1] for v in velocities) / n
    return max(math.hypot(v[0] - mx, v[1] - my) for v in velocities)
