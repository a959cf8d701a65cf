"""The Python module against the C++ experiment and against values known without it."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import neurodmc

SOURCE = pathlib.Path(os.environ["NEURODMC_SOURCE_DIR"])
BINARY = pathlib.Path(os.environ["NEURODMC_BINARY_DIR"])
WOOD_BERRY = str(SOURCE / "tools/scenarios/wood_berry.yaml")
WOOD_BERRY_1973_PLANT = str(SOURCE / "plant/models/wood_berry_1973.yaml")
WILLIAMS_OTTO_PLANT = str(SOURCE / "plant/models/williams_otto.yaml")
# Steady-state gains of the Wood-Berry column, (x_D, x_B) × (reflux, steam): Wood & Berry
# (1973), and Eq. 14 as Lee & Park (1992) print it (G22 = -19.8), which the scenario uses.
WOOD_BERRY_1973_GAINS = np.array([[12.8, -18.9], [6.6, -19.4]])
WOOD_BERRY_PAPER_GAINS = np.array([[12.8, -18.9], [6.6, -19.8]])
WOOD_BERRY_FEED_GAINS = np.array([[3.8], [4.9]])
# (experiment, scenario, cycles): enough cycles to see learning change the ISE, few enough
# for every test run.
RUNS = [("wb_train", "wood_berry.yaml", 2), ("wo", "williams_otto.yaml", 1)]


@pytest.fixture(scope="module", params=RUNS, ids=[run[0] for run in RUNS])
def runs(request, tmp_path_factory):
    """The experiment from neurodmc-experiment (a subprocess) and from Python, same inputs."""
    experiment, scenario, cycles = request.param
    scenario = str(SOURCE / "tools/scenarios" / scenario)
    out = tmp_path_factory.mktemp("cli")
    subprocess.run(
        [str(BINARY / "bin/neurodmc-experiment"), experiment.replace("_", "-"), "--scenario",
         scenario, "--cycles", str(cycles), "--no-plots", "--quiet", "--out", str(out)],
        check=True, timeout=120, stdout=subprocess.DEVNULL)
    summary = json.loads((out / "summary.json").read_text())["experiments"][experiment]
    python = neurodmc.run_scenario(scenario, experiment, cycles=cycles,
                                   out=str(tmp_path_factory.mktemp("python")))
    return {"cycles": cycles, "cli_folder": out / experiment, "cli_summary": summary,
            "python": python}


def test_ise_per_cycle_equals_the_cli(runs):
    python, summary = runs["python"], runs["cli_summary"]
    assert python["ise_per_cycle"].shape == (runs["cycles"], 2)
    np.testing.assert_allclose(python["ise_per_cycle"], summary["ise_per_cycle"], rtol=1e-12,
                               atol=0)
    np.testing.assert_allclose(python["summary"]["dmc_alone_ise"], summary["dmc_alone_ise"],
                               rtol=1e-12, atol=0)
    if runs["cycles"] > 1:  # learning did something: the second cycle is not the first
        assert not np.array_equal(python["ise_per_cycle"][0], python["ise_per_cycle"][1])


def test_time_series_equal_the_cli_csv(runs):
    folder = runs["cli_folder"]
    series = runs["python"]["time_series"]["nn_last_cycle"]
    with open(folder / "nn_last_cycle.csv") as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(folder / "nn_last_cycle.csv", delimiter=",", skiprows=1)
    assert list(series) == header
    for i, column in enumerate(header):
        np.testing.assert_allclose(series[column], table[:, i], rtol=1e-12, atol=1e-300)


def test_unknown_experiment_is_refused():
    with pytest.raises(ValueError, match="wb_train"):
        neurodmc.run_scenario(WOOD_BERRY, "no_such_experiment")


def test_step_response_settles_on_the_wood_berry_gains():
    model = neurodmc.StepResponseModel.from_scenario(WOOD_BERRY)
    assert (model.num_outputs, model.num_inputs, model.num_disturbances) == (2, 2, 1)
    np.testing.assert_allclose(model.input_step(model.horizon), WOOD_BERRY_PAPER_GAINS,
                               rtol=1e-9)
    np.testing.assert_allclose(model.disturbance_step(model.horizon), WOOD_BERRY_FEED_GAINS,
                               rtol=1e-9)
    with pytest.raises(IndexError):
        model.input_step(model.horizon + 1)


def test_wood_berry_plant_settles_on_its_gains():
    plant = neurodmc.Plant.from_file(WOOD_BERRY_1973_PLANT)
    assert plant.output_names == ["x_D", "x_B"]
    np.testing.assert_allclose(plant.steady_state["outputs"], [96.25, 0.5])
    for j in range(2):
        plant.reset()
        u = np.zeros(2)
        u[j] = 1.0
        for _ in range(200):  # 600 min, about 29 of the slowest time constant (21 min)
            y = plant.advance(u, np.zeros(1))
        np.testing.assert_allclose(y, WOOD_BERRY_1973_GAINS[:, j], rtol=1e-9)
    with pytest.raises(ValueError, match="wrong length"):
        plant.advance(np.zeros(3), np.zeros(1))


def test_williams_otto_stays_at_its_steady_state():
    plant = neurodmc.Plant.from_file(WILLIAMS_OTTO_PLANT)
    np.testing.assert_allclose(plant.steady_state["inputs"], [3.4, 621.0])
    for _ in range(10):
        y = plant.advance(np.zeros(2), np.zeros(1))
    np.testing.assert_allclose(y, 0.0, atol=1e-9)
    y = plant.advance(np.array([0.1, 0.0]), np.zeros(1))
    assert np.all(np.isfinite(y)) and np.any(np.abs(y) > 1e-9)


def test_dmc_gain_is_the_least_squares_gain_of_its_dynamic_matrix():
    model = neurodmc.StepResponseModel.from_scenario(WOOD_BERRY)
    dmc = neurodmc.Dmc(model, prediction_horizon=40, control_horizon=5,
                       output_weights=np.ones(2), move_suppression=np.ones(2))
    a = dmc.dynamic_matrix
    assert a.shape == (40 * 2, 5 * 2)
    np.testing.assert_array_equal(a[:2, :2], model.input_step(1))
    # Eq. 8 with Γ = I, Λ = I: K = (AᵀA + I)⁻¹ Aᵀ.
    np.testing.assert_allclose(dmc.gain, np.linalg.solve(a.T @ a + np.eye(10), a.T),
                               rtol=1e-8, atol=1e-12)
    at_rest = dmc.step(np.zeros(2), np.zeros(1), np.zeros(2))
    np.testing.assert_array_equal(at_rest["delta_u_total"], np.zeros(2))
    moves = dmc.step(np.zeros(2), np.zeros(1), np.array([1.0, 0.0]))
    # At rest the free response is zero, so the error is r over the horizon.
    error = np.tile([1.0, 0.0], 40)
    np.testing.assert_allclose(moves["delta_u_total"], (dmc.gain @ error)[:2], rtol=1e-10)


def test_mlp_forward_is_equation_1():
    mlp = neurodmc.Mlp([3, 4, 2])
    mlp.initialize_random(seed=7, scale=0.5)
    w1, w2 = mlp.weights
    assert w1.shape == (4, 3) and w2.shape == (2, 4)
    x = np.array([0.3, -0.2, 0.9])
    np.testing.assert_allclose(mlp.forward(x), np.tanh(w2 @ np.tanh(w1 @ x)), rtol=1e-14)
    mlp.weights = [np.zeros((4, 3)), np.ones((2, 4))]
    np.testing.assert_array_equal(mlp.forward(x), np.zeros(2))
    with pytest.raises(ValueError):
        mlp.forward(np.zeros(2))


def squared_output_error(mlp, weights, x, target):
    """E(W) = ½‖T − O^L(W; x)‖², the error Eq. 2's gradient step descends."""
    mlp.weights = weights
    return 0.5 * float(np.sum((target - mlp.forward(x)) ** 2))


def test_learner_steps_down_the_error_gradient_by_finite_differences():
    mlp = neurodmc.Mlp([2, 3, 2])
    mlp.initialize_random(seed=3, scale=0.5)
    scale_d, scale_u, eta = np.array([2.0]), np.array([0.3, 0.5]), 0.1
    learner = neurodmc.Learner(mlp, delays=[0, 1], disturbance_scale=scale_d,
                               output_scale=scale_u, learning_rate=eta)
    # The first sample has no earlier pass to learn through: U_n = scale · O^L(D(0) / scale).
    u0, e0 = learner.step(np.array([1.0]), np.array([0.05, -0.02]))
    assert e0 == 0.0
    x0 = learner.input
    np.testing.assert_array_equal(x0, [0.5, 0.0])  # D(0) / 2, and D(-1) = 0
    np.testing.assert_array_equal(u0, scale_u * mlp.forward(x0))
    before = [w.copy() for w in learner.network.weights]

    dud = np.array([0.05, -0.02])
    u1, e1 = learner.step(np.array([0.4]), dud)
    after = learner.network.weights
    assert e1 == pytest.approx(float(np.sum((dud / scale_u) ** 2)), rel=1e-15)
    # Eqs. 12-13: T = U_n(k-1)/scale + ΔU_d/scale, trained through the pass of x0. The change
    # is −η ∂E/∂W, by central differences.
    probe = neurodmc.Mlp([2, 3, 2])
    target = mlp.forward(x0) + dud / scale_u
    h = 1e-6
    for layer, w in enumerate(before):
        for index in np.ndindex(w.shape):
            up = [v.copy() for v in before]
            down = [v.copy() for v in before]
            up[layer][index] += h
            down[layer][index] -= h
            gradient = (squared_output_error(probe, up, x0, target) -
                        squared_output_error(probe, down, x0, target)) / (2 * h)
            assert after[layer][index] - w[index] == pytest.approx(-eta * gradient, abs=1e-10)
    # Then U_n(1) from the new weights and the new input [D(1), D(0)] / 2.
    np.testing.assert_array_equal(learner.input, [0.2, 0.5])
    probe.weights = after
    np.testing.assert_array_equal(u1, scale_u * probe.forward(learner.input))

    # learn=False keeps the weights; a wrong size is refused.
    learner.step(np.array([0.1]), dud, learn=False)
    for w, v in zip(after, learner.network.weights):
        np.testing.assert_array_equal(w, v)
    with pytest.raises(ValueError):
        learner.step(np.array([0.1, 0.2]), dud)
