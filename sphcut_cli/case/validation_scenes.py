"""Pydantic models of the validation scenes' case files: the oscillating plate, the colliding
rings and the heat-conduction cases (docs/validation.md)."""
import math
from typing import Annotated, Literal, Optional

from pydantic import Field, model_validator

from .models import (CaseBase, ElasticMaterial, Positive, Section, ThermalMaterial,
                     refuse_if_too_big)


class Plate(Section):
    length_m: Positive = 0.2
    thickness_m: Positive = 0.02
    particles_over_thickness: Annotated[int, Field(ge=3)] = 10
    clamp_length_fraction: Annotated[float, Field(gt=0, le=1)] = 0.25
    tip_speed_fraction: Annotated[float, Field(gt=0, le=0.2)] = 0.01
    end_time_s: Positive = 0.3
    # the held rows within 2h of the clamp face move as odd images of the plate (physics.ghosts),
    # so that the displacement vanishes on the face; false: they stay at rest, and the plate is
    # held on its first held row, half a spacing behind the face
    clamp_face_images: bool = True
    material: ElasticMaterial


class PlateCase(CaseBase):
    scene: Literal["oscillating_plate"]
    plate: Plate

    @model_validator(mode="after")
    def _size(self):
        p = self.plate
        dx = p.thickness_m / (p.particles_over_thickness - 1)
        n = p.particles_over_thickness * (p.length_m * (1 + p.clamp_length_fraction) / dx + 1)
        refuse_if_too_big(n, "plate.particles_over_thickness", p.particles_over_thickness)
        return self


class Rings(Section):
    inner_radius_m: Positive = 0.03
    outer_radius_m: Positive = 0.04
    centre_offset_m: Positive = 0.041
    speed_m_per_s: Positive = 238.0
    spacing_m: Positive = 0.5e-3
    end_time_s: Positive = 4e-4
    material: ElasticMaterial

    @model_validator(mode="after")
    def _ring(self):
        if self.inner_radius_m >= self.outer_radius_m:
            raise ValueError(f"inner_radius_m: must be < outer_radius_m ({self.outer_radius_m}),"
                             f" got {self.inner_radius_m}")
        return self


class RingsCase(CaseBase):
    scene: Literal["rings"]
    rings: Rings

    @model_validator(mode="after")
    def _size(self):
        r = self.rings
        n = 2 * math.pi * (r.outer_radius_m ** 2 - r.inner_radius_m ** 2) / r.spacing_m ** 2
        refuse_if_too_big(n, "rings.spacing_m", r.spacing_m)
        return self


class Heat(Section):
    length_m: Positive = 1e-3
    width_m: Positive = 0.1e-3
    spacing_m: Positive = 10e-6
    end_time_s: Positive = 5e-3
    initial_temperature_K: Positive = 300.0
    face_temperature_K: Positive = 1300.0
    material: ThermalMaterial
    second_material: Optional[ThermalMaterial] = None
    second_temperature_K: Positive = 300.0


class HeatCase(CaseBase):
    scene: Literal["heat_step", "heat_contact"]
    heat: Heat

    @model_validator(mode="after")
    def _second(self):
        if self.scene == "heat_contact" and self.heat.second_material is None:
            raise ValueError("heat.second_material: required for scene 'heat_contact'")
        h = self.heat
        n = 2 * (h.length_m / h.spacing_m + 1) * (h.width_m / h.spacing_m + 1)
        refuse_if_too_big(n, "heat.spacing_m", h.spacing_m)
        return self
