"""The CMAC: deterministic addresses, offline learning of known functions, online adaptation, save and load."""
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from mmlab.control.cmac import Cmac, splitmix64, thesis_config

FIXTURE = pathlib.Path(__file__).parent / "fixtures" / "cmac_addresses.json"


def smooth_2d(x):
    return np.sin(np.pi * x[:, :1]) * np.cos(0.5 * np.pi * x[:, 1:2])


def smooth_4d(x):
    first = np.sin(np.pi * x[:, 0]) * np.cos(0.5 * np.pi * x[:, 1]) + 0.5 * x[:, 2] * x[:, 3]
    second = np.exp(-x[:, 2] ** 2) - 0.3 * x[:, 0] * x[:, 3]
    return np.stack((first, second), axis=-1)


def test_splitmix64_matches_its_published_first_outputs():
    # the reference sequence of SplitMix64 for seed 0 (Steele, Lea and Flood 2014; Vigna's splitmix64.c)
    state, outputs = 0, []
    for _ in range(3):
        state, value = splitmix64(state)
        outputs.append(value)
    assert outputs == [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4, 0x06C45D188009454F]


def _recorded_addresses(case):
    config = thesis_config(case["n_inputs"], case["n_outputs"], case["hash_size"], [case["low"]] * case["n_inputs"],
                           [case["high"]] * case["n_inputs"])
    net = Cmac(config)
    return net, [net.activate(x).addresses.tolist() for x in case["inputs"]]


def test_addresses_equal_the_recorded_fixture():
    cases = json.loads(FIXTURE.read_text())["cases"]
    assert [c["n_inputs"] for c in cases] == [4, 10]  # Table 7.1 (base) and Table 7.2 (MM) sizes
    for case in cases:
        net, addresses = _recorded_addresses(case)
        assert addresses == case["addresses"]
        assert net.offsets[0, :4].tolist() == case["offsets_first"]
        assert net.hash_table[0, 0].tolist() == case["hash_first"]
        assert all(0 <= a < case["hash_size"] for row in addresses for a in row)


def test_addresses_are_the_same_in_another_process():
    script = ("import json, sys\n"
              "from mmlab.control.cmac import Cmac, thesis_config\n"
              "case = json.load(open(sys.argv[1]))['cases'][1]\n"
              "net = Cmac(thesis_config(10, 5, 50000, [-2.0] * 10, [2.0] * 10))\n"
              "print(json.dumps([net.activate(x).addresses.tolist() for x in case['inputs']]))\n")
    out = subprocess.run([sys.executable, "-c", script, str(FIXTURE)], capture_output=True, text=True, check=True,
                         env={"PYTHONHASHSEED": "12345", "PATH": ""})
    assert json.loads(out.stdout) == json.loads(FIXTURE.read_text())["cases"][1]["addresses"]


def test_each_layer_activates_one_cell_and_the_basis_is_a_partition_when_normalised():
    net = Cmac(thesis_config(4, 2, 5000, [-1] * 4, [1] * 4, normalised=True))
    active = net.activate([0.1, -0.5, 0.9, 0.0])
    assert active.addresses.shape == (150,) and active.basis.shape == (150,)
    assert active.basis.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.all(active.basis >= 0.0)
    binary = Cmac(thesis_config(4, 2, 5000, [-1] * 4, [1] * 4, field="binary"))
    np.testing.assert_array_equal(binary.activate([0.1, -0.5, 0.9, 0.0]).basis, np.ones(150))


def test_spline_output_is_continuous_across_cell_edges():
    net = Cmac(thesis_config(2, 1, 5000, [-1, -1], [1, 1]))
    net.weights[:] = np.random.RandomState(3).normal(size=net.weights.shape)
    xs = np.linspace(-1, 1, 4001)
    outputs = np.array([net.output(net.activate([x, 0.3]))[0] for x in xs])
    # the largest jump between neighbours 0.5 mm apart stays of the order of the slope times the spacing
    assert np.max(np.abs(np.diff(outputs))) < 20 * np.median(np.abs(np.diff(outputs))) + 1e-9
    binary = Cmac(thesis_config(2, 1, 5000, [-1, -1], [1, 1], field="binary"))
    binary.weights[:] = net.weights
    steps = np.abs(np.diff([binary.output(binary.activate([x, 0.3]))[0] for x in xs]))
    assert np.max(steps) > 0.3  # a binary CMAC's output jumps where a cell ends


def test_learns_a_smooth_2d_function_offline():
    rng = np.random.RandomState(0)
    train, test = rng.uniform(-1, 1, (3000, 2)), rng.uniform(-1, 1, (500, 2))
    net = Cmac(thesis_config(2, 1, 5000, [-1, -1], [1, 1]))  # Table 7.1 sizes, spline field
    history = net.train_offline(train, smooth_2d(train), epochs=10, shuffle_seed=1)
    assert history[-1] < history[0]
    # the function's RMS is 0.5; held-out points to 2 % of it
    assert net.rms_error(test, smooth_2d(test)) < 0.01


def test_the_base_runs_cmac_learns_a_smooth_4d_function_offline():
    from conftest import SCENARIOS
    from mmlab.scenarios import load_file
    from mmlab.sim.base_dynamic import make_base_cmac as make_cmac

    # the CMAC of the base runs (S8-1 and S8-2 share it): spline field, not normalised, Table 7.1's 5000 rows
    spec = load_file(SCENARIOS / "base_smc_cmac_circle.yaml").get("controller.cmac")
    net = make_cmac(spec)
    assert (net.config.field, net.config.normalised, net.config.hash_size) == ("spline", False, 5000)
    high = np.array(net.config.input_high)  # its input ranges (speed, yaw rate, accelerations)
    rng = np.random.RandomState(0)
    train, test = rng.uniform(-1, 1, (10000, 4)), rng.uniform(-1, 1, (500, 4))
    history = net.train_offline(train * high, smooth_4d(train), epochs=4, shuffle_seed=1)
    assert history[-1] < history[0]
    # the function's RMS is 0.68; measured on held-out points 0.295 (44 % of it; training points 0.194). The
    # table limits it: 5000 rows give each of the 150 layers 33 rows for its 6^4 = 1296 cells (a binary field
    # with 50000 rows reaches 0.06). 1 to 12 epochs stay within 0.29-0.32, other draws of the points 0.27-0.28
    assert net.rms_error(test * high, smooth_4d(test)) < 0.33


def test_online_adaptation_drives_the_output_towards_a_target_and_decay_bounds_it():
    net = Cmac(thesis_config(2, 2, 5000, [-1, -1], [1, 1], learning_rate=0.01, decay=0.0))
    target = np.array([2.0, -1.0])
    x = [0.2, 0.4]
    for _ in range(400):
        active = net.activate(x)
        net.adapt(active, target - net.output(active))  # s = the output error: a gradient step
    np.testing.assert_allclose(net.output(net.activate(x)), target, rtol=1e-3)
    # with e-modification and a persistent s the weights stay bounded: W -> phi s / (decay ||s||)
    leaky = Cmac(thesis_config(2, 2, 5000, [-1, -1], [1, 1], learning_rate=0.1, decay=1.0))
    s = np.array([1.0, 0.0])
    for _ in range(2000):
        leaky.adapt(leaky.activate(x), s)
    # (a cell hit by two layers settles at the mean of their two basis values)
    assert np.max(np.abs(leaky.weights)) <= np.max(leaky.activate(x).basis) + 1e-9
    assert np.max(np.abs(leaky.weights)) > 0.5 * np.max(leaky.activate(x).basis)


def test_clipped_inputs_are_reported():
    net = Cmac(thesis_config(3, 1, 5000, [-1] * 3, [1] * 3))
    active = net.activate([0.0, 1.5, -3.0])
    assert active.clipped == [False, True, True]
    np.testing.assert_array_equal(active.addresses, net.activate([0.0, 1.0, -1.0]).addresses)


def test_save_and_load_keep_config_and_weights(tmp_path):
    net = Cmac(thesis_config(4, 2, 5000, [-1, -2, -3, -4], [1, 2, 3, 4], seed=7))
    rng = np.random.RandomState(1)
    net.train_offline(rng.uniform(-1, 1, (200, 4)), rng.normal(size=(200, 2)))
    path = tmp_path / "weights.npz"
    net.save(str(path))
    again = Cmac.load(str(path))
    assert again.config == net.config
    np.testing.assert_array_equal(again.weights, net.weights)
    x = [0.3, -0.2, 2.0, 1.0]
    np.testing.assert_array_equal(again.output(again.activate(x)), net.output(net.activate(x)))


@pytest.mark.parametrize("change, message", [
    ({"divisions": 1}, "cmac.divisions: expected an integer >= 2"),
    ({"field": "gaussian"}, "cmac.field: expected one of spline, binary"),
    ({"learning_rate": -0.1}, "cmac.learning_rate"),
    ({"input_high": (1.0, -5.0)}, r"cmac.input_high\[1\]: must be finite and above input_low\[1\]"),
    ({"input_low": (0.0,)}, "expected 2 values each"),
])
def test_bad_config_names_the_field(change, message):
    ranges = {"input_low": change.pop("input_low", (-1, -1)), "input_high": change.pop("input_high", (1, 1))}
    with pytest.raises(ValueError, match=message):
        thesis_config(2, 1, 5000, **ranges, **change)


def test_wrong_weight_shape_is_refused():
    with pytest.raises(ValueError, match=r"weights: expected shape \(5000, 1\)"):
        Cmac(thesis_config(2, 1, 5000, [-1, -1], [1, 1]), weights=np.zeros((10, 1)))


def test_batch_activation_equals_one_at_a_time():
    for field, normalised in (("spline", False), ("spline", True), ("binary", False)):
        net = Cmac(thesis_config(3, 2, 5000, [-1, -2, 0], [1, 2, 5], field=field, normalised=normalised))
        net.weights[:] = np.random.RandomState(2).normal(size=net.weights.shape)
        inputs = np.random.RandomState(4).uniform(-3, 6, (50, 3))  # some outside the ranges
        addresses, basis, clipped = net.activate_batch(inputs)
        outputs = net.output_batch(addresses, basis)
        for k, x in enumerate(inputs):
            one = net.activate(x)
            np.testing.assert_array_equal(addresses[k], one.addresses)
            np.testing.assert_allclose(basis[k], one.basis, rtol=1e-12, atol=1e-300)
            assert clipped[k].tolist() == one.clipped
            np.testing.assert_allclose(outputs[k], net.output(one), rtol=1e-12)


def test_each_layer_addresses_its_own_rows():
    net = Cmac(thesis_config(4, 2, 5000, [-1] * 4, [1] * 4))
    rows = 5000 // 150
    for x in np.random.RandomState(9).uniform(-1, 1, (20, 4)):
        addresses = net.activate(x).addresses
        assert np.array_equal(addresses // rows, np.arange(150))  # layer j within [j R, (j + 1) R)
    with pytest.raises(ValueError, match="cmac.hash_size: expected at least one row per layer"):
        thesis_config(2, 1, 100, [-1, -1], [1, 1])


def test_the_cli_saves_a_runs_learned_weights(tmp_path):
    from conftest import ROOT

    out = tmp_path / "weights.npz"
    scenario = str(ROOT / "scenarios" / "base_smc_cmac_circle.yaml")
    done = subprocess.run([sys.executable, "-m", "mmlab", "run", scenario, "--set", "simulation.duration=2",
                           "--save-cmac", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    net = Cmac.load(str(out))
    assert net.config.hash_size == 5000 and net.weight_norm() > 0.0
    refused = subprocess.run([sys.executable, "-m", "mmlab", "run", scenario, "--set", "controller.feedforward=none",
                              "--set", "simulation.duration=1", "--save-cmac", str(out)], capture_output=True, text=True)
    assert refused.returncode == 1 and "this run has no CMAC" in refused.stderr
