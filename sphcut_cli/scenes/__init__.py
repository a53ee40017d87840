"""Scene builders: turn a validated case into particles, materials and numerics (SI)."""
from dataclasses import replace


def build_scene(case, points=None):
    """The Scene for a case: a batch of one, or of the grid points [(μ0, q), …] for a cut."""
    from . import cutting, heat, plate, rings
    if case.scene == "orthogonal_cut":
        scene = cutting.build(case, points)
    else:
        builders = {"oscillating_plate": plate.build, "rings": rings.build,
                    "heat_step": heat.build, "heat_contact": heat.build}
        scene = builders[case.scene](case)
    if scene.options.energy_books and scene.options.mechanics:
        scene.limits = replace(scene.limits, booked=True,
                               books_margin=case.numerics.books_margin)
    scene.limits = replace(scene.limits, max_unborne_strain=case.numerics.max_unborne_strain)
    if case.scene == "orthogonal_cut":
        scene.limits = replace(scene.limits,
                               max_detached_particles=case.cut.max_detached_particles)
    if case.numerics.stop_on_pairing is not None:
        scene.limits = replace(scene.limits, spacing_fatal=case.numerics.stop_on_pairing)
    return scene
