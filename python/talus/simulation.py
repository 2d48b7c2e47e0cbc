"""`talus.Simulation`: a test scripted step by step from Python. A case's sample is generated in its box of
four walls; the caller drives the walls (velocities or servo stresses) between steps, turns the breakage
check on or off, and reads the particles and contacts as numpy arrays. docs/python.md describes it."""
import os

from . import config_text

LEFT, RIGHT, BOTTOM, TOP = 0, 1, 2, 3  # the walls of the box (protocols/box.hpp)


class Simulation:
    """A sample of `config` (a case file or a dict, as talus.run takes; `set` as talus.run's) in its box:
    sample.*, material.*, dem.*, rock.*, fem.* and breakage.* apply, test.* does not (the script is the
    test). Every array attribute is a new numpy copy of the state when it is read, in SI units."""

    def __init__(self, config, set=None):
        from . import _core as core  # the compiled module; ImportError when this copy has none
        overrides = [config_text.set_argument(k, v) for k, v in (set or {}).items()]
        if isinstance(config, dict):
            self._s = core.Simulation("", config_text.toml_text(config), overrides)
        else:
            self._s = core.Simulation(os.fspath(config), "", overrides)

    def step(self, n=1):
        """n DEM steps (the breakage check every breakage.check_every steps while it is on); Ctrl-C is
        raised within 2000 steps; talus.RunError when the numerical health check fails."""
        self._s.step(int(n))
        return self

    breakage = property(lambda self: self._s.breakage, lambda self, on: setattr(self._s, "breakage", bool(on)),
                        doc="the breakage check on (True, the start when breakage.enabled) or off")
    step_count = property(lambda self: self._s.step_count, doc="steps done (int)")
    time = property(lambda self: self._s.time, doc="simulated time, s")
    dt = property(lambda self: self._s.dt, doc="the time step, s")
    thickness = property(lambda self: self._s.thickness, doc="out-of-plane thickness, m")
    kinetic_energy = property(lambda self: self._s.kinetic_energy, doc="of the particles, J")
    breaks = property(lambda self: self._s.breaks,
                      doc="every breakage event so far: a list of dicts (step, axial_strain, parent_id, child_a_id, "
                          "child_b_id, generation, first_mode, area_parent_m2)")
    positions = property(lambda self: self._s.positions, doc="(n, 2) centroids, m")
    velocities = property(lambda self: self._s.velocities, doc="(n, 2) m/s")
    angles = property(lambda self: self._s.angles, doc="(n,) rad")
    angular_velocities = property(lambda self: self._s.angular_velocities, doc="(n,) rad/s")
    areas = property(lambda self: self._s.areas, doc="(n,) m^2")
    ids = property(lambda self: self._s.ids, doc="(n,) the particles' stable ids (int64)")
    generations = property(lambda self: self._s.generations, doc="(n,) 0 for original particles")
    contact_ids = property(lambda self: self._s.contact_ids,
                           doc="(m, 2) the ids of the two particles of each contact, smaller first")
    contact_normal_forces = property(lambda self: self._s.contact_normal_forces, doc="(m,) N")
    contact_forces = property(lambda self: self._s.contact_forces,
                              doc="(m, 2) the total force on the second particle, N")

    @property
    def axial_strain(self):
        """(h0 - h) / h0 of the box's height h from its height h0 at the start or at the last
        reset_axial_strain() (compression positive); the breakage events record it."""
        return self._s.axial_strain

    def reset_axial_strain(self):
        """Measures axial_strain from the box's height now (e.g. after a compaction)."""
        self._s.reset_axial_strain()

    @property
    def width(self):
        """The box's width, m."""
        return self._s.wall_position(RIGHT)[0] - self._s.wall_position(LEFT)[0]

    @property
    def height(self):
        """The box's height, m."""
        return self._s.wall_position(TOP)[1] - self._s.wall_position(BOTTOM)[1]

    def wall_position(self, wall):
        """A point (x, y) of the wall's line, m (LEFT and RIGHT: x is the wall; BOTTOM and TOP: y)."""
        return self._s.wall_position(wall)

    def wall_stress(self, wall):
        """The particles' normal stress on the wall, Pa, compression positive."""
        return self._s.wall_stress(wall)

    def set_wall_velocity(self, wall, velocity):
        """Moves the wall at `velocity` (m/s, positive into the sample) from the next step on."""
        self._s.set_wall_velocity(wall, float(velocity))

    def set_wall_servo(self, wall, stress, max_speed):
        """Moves the wall so that its stress approaches `stress` (Pa), at most `max_speed` (m/s)."""
        self._s.set_wall_servo(wall, float(stress), float(max_speed))

    def set_friction(self, friction):
        """The particles' contact friction coefficient from the next step on (material.friction at the start)."""
        self._s.set_friction(float(friction))

    def compact(self, stress, max_speed, tolerance=0.02, every=500, max_steps=500000):
        """Servos the four walls to `stress` (Pa) until each wall's stress is within `tolerance` of it at
        the end of a block of `every` steps; returns the steps taken (talus.RunError after max_steps)."""
        from .errors import RunError
        for wall in (LEFT, RIGHT, BOTTOM, TOP):
            self.set_wall_servo(wall, stress, max_speed)
        start = self.step_count
        while self.step_count - start < max_steps:
            self.step(every)
            if all(abs(self.wall_stress(w) / stress - 1.0) <= tolerance for w in (LEFT, RIGHT, BOTTOM, TOP)):
                return self.step_count - start
        raise RunError("the box did not reach {} Pa on every wall in {} steps".format(stress, max_steps))
