"""Communication graphs in a scenario file: the named topologies and whether consensus can be reached on a graph
(lab issue 13).  The laws on a graph (its Laplacian, eq. 61) are :mod:`mmlab.control.consensus`'s.

``adjacency[i][j] = w_ij > 0`` when robot i RECEIVES from robot j (an edge j -> i), 0 otherwise, no self-loops.
Velocity consensus is reached if and only if the graph has a directed spanning tree: a robot (a root) whose
information reaches every other one, directly or through others.  Strong connectivity (every robot a root; paper 2's
Theorem 2 assumes it) is enough but not needed; without any root two groups never hear of each other and cannot
agree, whatever the law (:func:`graph_problem`, a refusal); with roots but not all robots roots, everyone ends at the
roots' velocity (:func:`graph_warning`, a warning).
"""
from __future__ import annotations

import math

TOPOLOGIES = ("ring", "line", "all", "custom")


def topology(name, count):
    """The adjacency (count x count, lists of floats) of a named topology, unit weights.

    ``"ring"``: robot i hears robot i - 1 (mod count), paper 2's topology 1 for three robots; ``"line"``: robot i
    hears robot i - 1 for i >= 1, robot 0 hears no one (a directed line, rooted at robot 0); ``"all"``: every
    robot hears every other one.

        >>> topology("ring", 3)
        [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    count = int(count)
    if count < 1:
        raise ValueError("count: at least one robot is needed, got {!r}".format(count))
    out = [[0.0] * count for _ in range(count)]
    if name == "ring":
        if count > 1:
            for i in range(count):
                out[i][(i - 1) % count] = 1.0
    elif name == "line":
        for i in range(1, count):
            out[i][i - 1] = 1.0
    elif name == "all":
        for i in range(count):
            for j in range(count):
                if i != j:
                    out[i][j] = 1.0
    else:
        raise ValueError("topology: {!r} is not one of ring, line, all (a custom graph is given by its adjacency)"
                         .format(name))
    return out


def check_adjacency(adjacency, count=None):
    """The adjacency as lists of floats; ValueError naming the entry that is not square, negative, not finite or
    on the diagonal."""
    rows = [list(r) for r in adjacency]
    n = len(rows)
    if count is not None and n != count:
        raise ValueError("adjacency: {} rows for {} robots".format(n, count))
    out = []
    for i, row in enumerate(rows):
        if len(row) != n:
            raise ValueError("adjacency[{}]: {} entries, a square matrix of {} needs {}".format(i, len(row), n, n))
        clean = []
        for j, value in enumerate(row):
            value = float(value)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError("adjacency[{}][{}]: {!r} must be a weight >= 0 (0: robot {} does not hear robot {})"
                                 .format(i, j, value, i, j))
            if i == j and value != 0.0:
                raise ValueError("adjacency[{0}][{0}]: a robot does not send to itself; the diagonal must be 0".format(i))
            clean.append(value)
        out.append(clean)
    return out


def reached_from(adjacency, source):
    """The robots that information sent by ``source`` reaches (itself included), following edges j -> i."""
    seen, todo = {source}, [source]
    n = len(adjacency)
    while todo:
        j = todo.pop()
        for i in range(n):
            if adjacency[i][j] > 0.0 and i not in seen:
                seen.add(i)
                todo.append(i)
    return seen


def spanning_roots(adjacency):
    """The robots from which every robot can be reached (the roots of a directed spanning tree); empty when
    the graph has none, all robots when it is strongly connected.

        >>> spanning_roots(topology("line", 3)), spanning_roots(topology("ring", 3))
        ([0], [0, 1, 2])
    """
    n = len(adjacency)
    return [k for k in range(n) if len(reached_from(adjacency, k)) == n]


def strongly_connected(adjacency):
    """True when every robot reaches every other one."""
    return len(spanning_roots(adjacency)) == len(adjacency)


def graph_problem(adjacency):
    """Why velocity consensus cannot be reached on this graph (a sentence), or None when it can.

        >>> print(graph_problem([[0, 1, 0], [1, 0, 0], [0, 0, 0]]))
        no robot's velocity reaches all the others: robot 2 is never heard by robots 0, 1, and robot 0 is never heard by robot 2; these groups can never agree on a velocity (give the graph a robot that every other one hears, directly or through others)
    """
    n = len(adjacency)
    if n < 2 or spanning_roots(adjacency):
        return None
    best = max(range(n), key=lambda k: len(reached_from(adjacency, k)))
    reach = reached_from(adjacency, best)
    missing = sorted(set(range(n)) - reach)
    other = missing[0]
    other_reach = reached_from(adjacency, other)
    unheard = sorted(set(range(n)) - other_reach)
    return ("no robot's velocity reaches all the others: robot {} is never heard by robot{} {}, and robot {} is "
            "never heard by robot{} {}; these groups can never agree on a velocity (give the graph a robot that "
            "every other one hears, directly or through others)").format(
                other, "s" if len(unheard) > 1 else "", ", ".join(str(k) for k in unheard),
                best, "s" if len(missing) > 1 else "", ", ".join(str(k) for k in missing))


def graph_warning(adjacency):
    """A note when consensus is reached but the graph is not strongly connected (the roots' velocity wins), or
    None."""
    roots = spanning_roots(adjacency)
    if not roots or len(roots) == len(adjacency):
        return None
    return ("the communication graph is not strongly connected: only robot{} {} reach{} every other robot, so all "
            "end at {} velocity (paper 2's Theorem 2 assumes a strongly connected graph)").format(
                "s" if len(roots) > 1 else "", ", ".join(str(k) for k in roots), "" if len(roots) > 1 else "es",
                "their" if len(roots) > 1 else "its")
