"""Reference solution: one step of delayed velocity consensus (sources.html#team-transport)."""


def laplacian(adjacency):
    # L = D - A, D = diag(d_i) with d_i = sum_j w_ij the in-degree: what robot i hears (row i)
    n = len(adjacency)
    return [[(sum(adjacency[i]) if i == j else 0.0) - adjacency[i][j] for j in range(n)] for i in range(n)]


def consensus_acceleration(own_velocity, heard_velocities, weights, gain):
    degree = sum(weights)
    if degree <= 0.0:
        return [0.0, 0.0]  # hears no one: nothing to agree with
    ax = sum(w * (v[0] - own_velocity[0]) for v, w in zip(heard_velocities, weights))
    ay = sum(w * (v[1] - own_velocity[1]) for v, w in zip(heard_velocities, weights))
    return [gain * ax / degree, gain * ay / degree]


def _sent(history, delay_steps):
    # the sample delay_steps before the newest; before the first one, the first one (what the receiver assumes)
    return history[max(len(history) - 1 - delay_steps, 0)]


def consensus_step(velocities_history, adjacency, delay_steps, gain, dt):
    following = []
    for i, row in enumerate(adjacency):
        heard = [_sent(velocities_history[j], delay_steps) for j in range(len(row)) if row[j] > 0.0]
        weights = [w for w in row if w > 0.0]
        own = velocities_history[i][-1]
        acceleration = consensus_acceleration(own, heard, weights, gain)
        following.append([own[0] + dt * acceleration[0], own[1] + dt * acceleration[1]])
    return following
