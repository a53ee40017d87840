"""The CUDA engine on a machine without a GPU: numba-cuda is the NVIDIA
package, every kernel types and compiles to PTX for sm_90, and in the simulator the kernels
advance a tiny batched cut (with either return), the corrected plate and the heat step exactly as the CPU engine
does."""
import json
import os
import subprocess
import sys

import pytest
from numba import cuda

from sphcut_cli.engine.cuda_kernels import signatures
from sphcut_cli.engine.cuda_offline import compile_ptx, enable_offline_ptx, type_check
from sphcut_cli.physics.build import PhysicsOptions
from tests.conftest import CASES, ROOT

BUILDS = {"cut-fp64": PhysicsOptions(contact=True),
          "cut-fp32": PhysicsOptions(precision="float32", contact=True),
          "cut-reference-return": PhysicsOptions(contact=True, return_norm="reference_solver"),
          "elastic-plate": PhysicsOptions(conduction=False, plasticity=False,
                                          gradient_correction=True, image_ghosts=True,
                                          shifted_artificial_stress=True),
          "heat-only": PhysicsOptions(mechanics=False, mirror_ghosts=True),
          "cut-symplectic-euler": PhysicsOptions(contact=True, integrator="symplectic_euler"),
          "cut-kinematic-contact": PhysicsOptions(contact=True, contact_method="kinematic",
                                                  integrator="symplectic_euler"),
          "cut-reference-slip": PhysicsOptions(contact=True, contact_slip="reference_solver")}


def test_numba_cuda_is_the_nvidia_package_not_numbas_deprecated_copy():
    assert cuda.implementation == "NVIDIA"


def test_the_offline_shim_still_finds_what_it_patches():
    import numba.cuda.dispatcher as dispatcher
    assert callable(dispatcher.get_current_device)   # the private name the shim replaces
    assert enable_offline_ptx((9, 0)) is True        # no GPU and no simulator here
    assert dispatcher.get_current_device().compute_capability == (9, 0)


# the builds compiled to PTX below are typed and lowered there
PTX_BUILDS = ("cut-fp64", "cut-fp32")


@pytest.mark.parametrize("build", [b for b in BUILDS if b not in PTX_BUILDS])
def test_every_kernel_types_and_lowers(build):
    names = signatures(BUILDS[build])
    assert {"predict", "rates", "correct", "count_neighbours", "fill_neighbours"} <= set(names)
    if BUILDS[build].integrator == "symplectic_euler":
        assert {"kick", "rates_kinematic"} <= set(names)
    assert ("contact_kick" in names) == (BUILDS[build].contact_method == "kinematic")
    for name in names:
        type_check(BUILDS[build], name)


@pytest.mark.parametrize("build", PTX_BUILDS)
def test_every_kernel_compiles_to_ptx_for_sm_90(build):
    names = signatures(BUILDS[build])
    assert {"predict", "rates", "correct", "count_neighbours", "fill_neighbours"} <= set(names)
    ptx = {name: compile_ptx(BUILDS[build], name) for name in names}
    for name, text in ptx.items():
        assert ".target sm_90" in text and ".entry" in text, name
    f32_ops = ptx["rates"].count(".f32")
    if build == "cut-fp32":
        assert f32_ops > 100      # the pair arithmetic runs in float32 ...
    else:
        assert f32_ops < 10       # ... and in float64 by default


def _simulate(*args):
    env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1", NUMBA_DISABLE_JIT="1")
    r = subprocess.run([sys.executable, str(ROOT / "tests" / "engine" / "cuda_sim_check.py"),
                        *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_simulated_cuda_engine_matches_the_cpu_engine_on_a_batched_cut_in_contact():
    rep = _simulate(str(CASES / "ti6al4v-quick.toml"), "3")
    # a tiny cut (the simulator is slow), with the thermal tool of the case
    assert rep["n_particles"] <= 400 and rep["n_cases"] == 2 and rep["in_contact"] > 0
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


def test_simulated_cuda_engine_matches_the_cpu_engine_with_the_reference_solvers_return():
    rep = _simulate(str(CASES / "ti6al4v-quick.toml"), "3",
                    'numerics.return_norm="reference_solver"')
    assert rep["return_norm"] == "reference_solver" and rep["plastic"] > 0
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


def test_simulated_cuda_engine_matches_the_cpu_engine_with_the_workpiece_resting_ahead():
    # the tiny cut's last columns rest (workpiece.moving_ahead_mm, twice its 0.1 mm height)
    rep = _simulate(str(CASES / "ti6al4v-quick.toml"), "3", "workpiece.moving_ahead_mm=0.2")
    assert rep["resting"] > 0 and rep["in_contact"] > 0
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


@pytest.mark.parametrize("contact", [('numerics.contact="kinematic"',
                                      'numerics.integrator="symplectic_euler"'),
                                     ('numerics.contact_slip="reference_solver"',)])
def test_simulated_cuda_engine_matches_the_cpu_engine_with_each_contact(contact):
    rep = _simulate(str(CASES / "ti6al4v-quick.toml"), "3", *contact)
    assert rep["in_contact"] > 0 and rep["contact"] in (["kinematic", "tangential"],
                                                        ["penalty", "reference_solver"])
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


def test_simulated_cuda_engine_matches_the_cpu_engine_on_the_corrected_plate():
    rep = _simulate("plate", "3")
    assert rep["corrected"] and rep["n_particles"] <= 200
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


@pytest.mark.parametrize("scene", ["cut", "plate"])
def test_simulated_cuda_engine_matches_the_cpu_engine_with_the_symplectic_euler_scheme(scene):
    # the kick and the kinematic gather; on the plate the images' velocities after the kick
    se = 'numerics.integrator="symplectic_euler"'
    rep = _simulate(str(CASES / "ti6al4v-quick.toml"), "3", se) if scene == "cut" else \
        _simulate("plate", "3", se)
    assert rep["integrator"] == "symplectic_euler"
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


def test_simulated_cuda_engine_matches_the_cpu_engine_on_the_heat_step_with_mirror_ghosts():
    rep = _simulate("heat", "5")
    assert rep["n_ghosts"] > 50
    for k in ("s", "d", "aux", "cont", "iv"):
        assert rep[k] <= 1e-13, (k, rep[k])


def test_simulated_cell_sort_is_the_cpu_counting_sort_by_id_within_cells():
    rep = _simulate("sort")
    assert rep["occupied_cells"] > 50
    assert rep["cells_equal"] and rep["start_equal"] and rep["perm_equal"] and rep["count_zeroed"]


def test_engine_auto_is_the_cpu_without_a_gpu_and_cuda_is_refused_in_one_line():
    from sphcut_cli.errors import Unavailable
    from sphcut_cli.simulate import make_engine
    assert make_engine("auto", PhysicsOptions()).name == "cpu"
    with pytest.raises(Unavailable, match="no CUDA GPU"):
        make_engine("cuda", PhysicsOptions())
