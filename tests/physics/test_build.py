"""A loop is compiled once for every build that agrees on the fields its bodies read
(physics.build.bodies_build): that is right only if the bodies read no other field."""
import dataclasses
import inspect

import pytest

from sphcut_cli.engine.cpu import make_cpu_kernels
from sphcut_cli.engine.pair_sums import make_pair_sums
from sphcut_cli.physics.build import (
    RATES_FIELDS, PhysicsOptions, bodies_build, make_scalar_physics,
)
from sphcut_cli.physics.gradient_moments import make_moments_i
from sphcut_cli.physics.rates import make_rates_i

SWITCHES = [f.name for f in dataclasses.fields(PhysicsOptions) if isinstance(f.default, bool)]


class Reads:
    """The options, recording every field read."""

    def __init__(self, options):
        self._options, self.read = options, set()

    def __getattr__(self, name):
        self.read.add(name)
        return getattr(self._options, name)


@pytest.mark.parametrize("options", [
    PhysicsOptions(),
    PhysicsOptions(precision="float32", return_norm="reference_solver"),
    PhysicsOptions(**{f: True for f in SWITCHES}),
    PhysicsOptions(**{f: False for f in SWITCHES}),
])
def test_the_rates_read_no_field_but_those_of_their_build(options):
    reads = Reads(options)
    make_rates_i(make_scalar_physics(options.precision), reads)
    assert reads.read and reads.read <= set(RATES_FIELDS), reads.read - set(RATES_FIELDS)


def test_the_moments_read_the_precision_only():
    # the moments' maker takes the scalar physics of one precision, no build
    assert list(inspect.signature(make_moments_i).parameters) == ["ph"]


def test_builds_that_differ_outside_a_loops_fields_share_it():
    cut = PhysicsOptions(contact=True)
    reference = dataclasses.replace(cut, return_norm="reference_solver", plasticity=False)
    a, b = make_cpu_kernels(cut), make_cpu_kernels(reference)
    for shared in ("rates", "rates_finish", "count_neighbours", "fill_neighbours",
                   "index_by_id", "derived"):
        assert a[shared] is b[shared], shared
    assert a["correct"] is not b["correct"] and a["predict"] is not b["predict"]
    assert make_pair_sums(cut, False) is make_pair_sums(reference, False)
    assert make_pair_sums(cut, False) is not make_pair_sums(
        dataclasses.replace(cut, energy_books=False), False)
    assert bodies_build(("moments_i",), reference) == PhysicsOptions()
