"""JSBSim models written from the project's aircraft files, and the planet they fly over (the XML text).

``model_xml(aircraft)`` turns an ``Aircraft`` into a JSBSim aircraft definition (XML text) that flies the
same equations as ``sim/``: the same weight and pitch inertia, wing area and chord, a thrust at the thrust
angle (an external force through the CG, in body axes, its magnitude written by the caller), the same
C_L(alpha), C_D(alpha) (analytic or tabulated) and the same pitching moment C_m(alpha, delta, q c / 2V)
about the CG, with the pitch effector position ``delta`` (rad, + trailing edge down) read from a property
the caller writes every step. With ``pitch="hold"`` the pitching moment is instead an attitude hold,
I psi'' = I (w^2 (psi_cmd - psi) - 2 z w q): started at psi_cmd with q = 0 it is exactly zero for ever, so
the attitude is held exactly (the ideal constant-psi law) and the aircraft's own pitch model is not needed.

The planet: JSBSim always flies over a sphere. ``Planet.flat()`` is a non-rotating sphere 100 times the
Earth's radius whose GM gives g = 32.174 ft/s^2 (SPEC) at sea level: its curvature, gravity gradient and
centrifugal relief are 100 times smaller than the Earth's (below 1e-6 g here). ``Planet.jsbsim_earth()``
is a non-rotating sphere of the Earth's equatorial radius with JSBSim's own GM: g = 32.147 ft/s^2 there,
the sphere a like-for-like check would fly over by default; the cross-check measures its effect.

A law that sets the effector (``qdomain.effector``) can be written into the model too (``effector=law``):
the model then holds the effector itself and nothing writes it during the run. Stick fixed: the setting is
``DELTA_PROPERTY``, written once before the run and never again. Scheduled: the effector is a function of
the model's own Q = qbar S / W (``Q_PROPERTY``), the law's table with JSBSim's linear interpolation, held at
its ends as ``numpy.interp`` holds them, evaluated in the aerodynamics before C_m (JSBSim computes qbar from
the step's state before the aerodynamics, so the effector is that of the state's own Q, as in ``sim/``).

The aerodynamic and pitch models and the effector laws are written by functions chosen by their class
(``functools.singledispatch``): a new model class or law registers its writer here.
"""


import math
import re
from dataclasses import dataclass
from functools import singledispatch

import numpy as np

from aircraft import Aircraft, AnalyticAero, InputError, LinearPitch, TabulatedAero, TabulatedPitch
from aircraft.constants import DEG, G0_FT_S2
from qdomain.effector import Scheduled

JSBSIM_SLUG_LB = 32.174049
"""JSBSim's pounds per slug (FGJSBBase::slugtolb): it takes the mass as emptywt / 32.174049, not / 32.174."""

EARTH_RADIUS_FT = 20925646.32546
"""JSBSim's default (WGS84) semimajor axis, ft."""

JSBSIM_GM_FT3_S2 = 14.0764417572e15
"""JSBSim's default (WGS84) gravitational parameter, ft^3/s^2."""

FLAT_RADIUS_FACTOR = 100.0
"""The 'flat' planet is this many Earth radii: curvature effects scale with 1/R."""

DELTA_PROPERTY = "fcs/skijump-delta-rad"
PSI_CMD_PROPERTY = "fcs/skijump-psi-cmd-rad"
Q_PROPERTY = "aero/function/skijump-q-nd"  # Q = qbar S / W, the Q domain's variable (scheduled effector)
SCHEDULED_DELTA_PROPERTY = "aero/function/skijump-delta-rad"  # the scheduled effector position, rad
THRUST_PROPERTY = "external_reactions/thrust/magnitude"
HOLD_OMEGA_RAD_S = 20.0  # attitude hold of pitch="hold" (only acts if the attitude leaves its command)
HOLD_ZETA = 1.0
CUBIC_TABLE_STEP_DEG = 0.05  # a cubic-spline table is written as a linear table at this spacing


@dataclass(frozen=True)
class Planet:
    """A non-rotating sphere: radius (ft) and gravitational parameter (ft^3/s^2)."""

    name: str
    radius_ft: float
    gm_ft3_s2: float

    @property
    def surface_gravity_ft_s2(self) -> float:
        return self.gm_ft3_s2 / self.radius_ft ** 2

    @staticmethod
    def flat() -> "Planet":
        """100 Earth radii, sea-level gravity exactly the SPEC's 32.174 ft/s^2."""
        radius = FLAT_RADIUS_FACTOR * EARTH_RADIUS_FT
        return Planet("flat", radius, G0_FT_S2 * radius ** 2)

    @staticmethod
    def jsbsim_earth() -> "Planet":
        """The Earth's equatorial radius with JSBSim's GM (32.147 ft/s^2 at sea level), not rotating."""
        return Planet("jsbsim-earth", EARTH_RADIUS_FT, JSBSIM_GM_FT3_S2)


def planet_xml(planet: Planet) -> str:
    """JSBSim planet file: sphere (semimajor = semiminor), no rotation, J2 = 0."""
    return (
        '<?xml version="1.0"?>\n'
        f'<planet name="skijump-{planet.name}">\n'
        f'  <semimajor_axis unit="FT"> {planet.radius_ft!r} </semimajor_axis>\n'
        f'  <semiminor_axis unit="FT"> {planet.radius_ft!r} </semiminor_axis>\n'
        '  <rotation_rate unit="RAD/SEC"> 0.0 </rotation_rate>\n'
        f'  <GM unit="FT3/SEC2"> {planet.gm_ft3_s2!r} </GM>\n'
        '  <J2> 0.0 </J2>\n'
        '</planet>\n'
    )


def model_name(aircraft: Aircraft, pitch: str = "model") -> str:
    """JSBSim model name (also its folder and file name): 'skijump_f16', 'skijump_f16_hold'."""
    stem = re.sub(r"[^a-z0-9]+", "", aircraft.name.lower()) or "aircraft"
    return f"skijump_{stem}" + ("_hold" if pitch == "hold" else "")


def _num(x: float) -> str:
    """Shortest text that reads back as the same double."""
    return repr(float(x))


def _table_1d(x_rad, y, var: str = "aero/alpha-rad", indent: str = "    ") -> str:
    rows = "\n".join(f"{indent}    {_num(a)} {_num(v)}" for a, v in zip(x_rad, y, strict=True))
    return (f"{indent}<table>\n{indent}  <independentVar lookup=\"row\">{var}</independentVar>\n"
            f"{indent}  <tableData>\n{rows}\n{indent}  </tableData>\n{indent}</table>")


def _table_2d(rows_rad, cols_rad, grid, row_var: str, col_var: str, indent: str = "    ") -> str:
    head = f"{indent}    " + " ".join(_num(c) for c in cols_rad)
    body = "\n".join(f"{indent}    {_num(a)} " + " ".join(_num(v) for v in line)
                     for a, line in zip(rows_rad, np.asarray(grid), strict=True))
    return (f"{indent}<table>\n{indent}  <independentVar lookup=\"row\">{row_var}</independentVar>\n"
            f"{indent}  <independentVar lookup=\"column\">{col_var}</independentVar>\n"
            f"{indent}  <tableData>\n{head}\n{body}\n{indent}  </tableData>\n{indent}</table>")


def _function(name: str, description: str, body: str) -> str:
    return f"  <function name=\"{name}\">\n   <description>{description}</description>\n{body}\n  </function>"


@singledispatch
def _lift_drag_functions(aero) -> list[str]:
    """C_L and C_D as functions of aero/alpha-rad, exactly as ``aircraft.aero`` evaluates them."""
    raise InputError(f"cannot write a JSBSim model for aerodynamics of type {type(aero).__name__}")


@_lift_drag_functions.register
def _(aero: AnalyticAero) -> list[str]:
    slope_rad = aero.cl_alpha_per_deg / DEG
    offset = -aero.cl_alpha_per_deg * aero.alpha_zero_lift_deg
    cl = (f"    <sum>\n      <value>{_num(offset)}</value>\n      <product><value>{_num(slope_rad)}</value>"
          "<property>aero/alpha-rad</property></product>\n    </sum>")
    cd = (f"    <sum>\n      <value>{_num(aero.cd0)}</value>\n      <product><value>{_num(aero.k_induced)}</value>"
          "<property>aero/function/skijump-cl</property><property>aero/function/skijump-cl</property>"
          "</product>\n    </sum>")
    text = "report analytic form C_L = C_La (alpha - alpha_0L), C_D = C_D0 + K C_L^2"
    return [_function("aero/function/skijump-cl", f"lift coefficient, {text}", cl),
            _function("aero/function/skijump-cd", "drag coefficient, C_D0 + K C_L^2", cd)]


@_lift_drag_functions.register
def _(aero: TabulatedAero) -> list[str]:
    alpha = np.asarray(aero.alpha_rad, dtype=float)
    if aero.interpolation == "cubic":  # JSBSim interpolates linearly: sample the spline finely
        alpha = np.append(np.arange(alpha[0], alpha[-1], CUBIC_TABLE_STEP_DEG * DEG), alpha[-1])
    cl, cd = aero.coefficients(alpha)
    return [_function("aero/function/skijump-cl", "lift coefficient, table against alpha", _table_1d(alpha, cl)),
            _function("aero/function/skijump-cd", "drag coefficient, table against alpha", _table_1d(alpha, cd))]


def _qhat(half_chord_ft: float) -> str:
    """qhat = q c / 2V from the step's own pitch rate and airspeed. Not JSBSim's aero/ci2vel: FGAerodynamics
    updates it after it has run these functions, so they would read the previous step's c / 2V (measured: a
    first-order error, 3e-5 of the F-16's stick-fixed launch speed at 1/120 s, whatever the integrator)."""
    return (f"<quotient><product><value>{_num(half_chord_ft)}</value><property>velocities/q-aero-rad_sec</property>"
            "</product><property>velocities/vt-fps</property></quotient>")


def _pitch_function(aircraft: Aircraft, delta_var: str = DELTA_PROPERTY) -> str:
    """C_m(alpha, delta, qhat) about the CG as in ``aircraft.pitch.moment`` (radians), the effector position
    read from the property ``delta_var``."""
    return _pitch_body(aircraft.pitch.moment, delta_var, 0.5 * aircraft.mean_chord_ft)


@singledispatch
def _pitch_body(moment, delta_var: str, half_chord_ft: float) -> str:
    raise InputError(f"cannot write a JSBSim model for a pitch model of type {type(moment).__name__}")


@_pitch_body.register
def _(moment: LinearPitch, delta_var: str, half_chord_ft: float) -> str:
    body = (f"    <sum>\n      <value>{_num(moment.cm0)}</value>\n"
            f"      <product><value>{_num(moment.cm_alpha_per_rad)}</value><property>aero/alpha-rad</property>"
            "</product>\n"
            f"      <product><value>{_num(moment.cm_q_per_rad)}</value>{_qhat(half_chord_ft)}</product>\n"
            f"      <product><value>{_num(moment.cm_delta_per_rad)}</value><property>{delta_var}</property>"
            "</product>\n    </sum>")
    return _function("aero/function/skijump-cm", "pitching moment coefficient about the CG, linear", body)


@_pitch_body.register
def _(moment: TabulatedPitch, delta_var: str, half_chord_ft: float) -> str:
    table = _table_2d(moment.alpha_rad, moment.delta_rad, moment.cm_grid, "aero/alpha-rad", delta_var,
                      indent="      ")
    damping = f"<product><value>{_num(moment.cm_q_per_rad)}</value>{_qhat(half_chord_ft)}</product>"
    body = f"    <sum>\n{table}\n      {damping}\n    </sum>"
    return _function("aero/function/skijump-cm", "pitching moment coefficient about the CG, "
                     "table C_m(alpha, delta) + C_mq q c/2V", body)


@singledispatch
def effector_property(law) -> str:
    """The property C_m reads the effector position from in the model written with ``effector=law``. By
    default DELTA_PROPERTY, which the caller writes (once, for a held setting; each step, for a controller)."""
    return DELTA_PROPERTY


@singledispatch
def _effector_functions(law, aircraft: Aircraft) -> list[str]:
    """The functions that compute the effector in the model (by default none: see ``effector_property``)."""
    return []


@effector_property.register
def _(law: Scheduled) -> str:
    return SCHEDULED_DELTA_PROPERTY


@_effector_functions.register
def _(law: Scheduled, aircraft: Aircraft) -> list[str]:
    s_over_w = aircraft.wing_area_ft2 / aircraft.weight_lb
    q_nd = f"    <product><value>{_num(s_over_w)}</value><property>aero/qbar-psf</property></product>"
    table = _table_1d(law.q_points, law.delta_points_rad, var=Q_PROPERTY)
    return [_function(Q_PROPERTY, "Q = qbar S / W, the Q domain's nondimensional dynamic pressure", q_nd),
            _function(SCHEDULED_DELTA_PROPERTY, "effector position (rad) against Q: the scheduled law's table, "
                      "linear, held at its ends", table)]


def model_xml(aircraft: Aircraft, pitch: str = "model", effector=None) -> str:
    """The JSBSim aircraft definition of ``aircraft`` (see the module docstring). ``pitch``: "model" (the
    aircraft's C_m with the effector at DELTA_PROPERTY) or "hold" (exact attitude hold at PSI_CMD_PROPERTY).
    ``effector``: a law that sets the effector, written into the model (pitch "model" only; None: the
    effector is DELTA_PROPERTY, written by the caller)."""
    if pitch not in ("model", "hold"):
        raise InputError(f"pitch {pitch!r}: allowed model, hold")
    if aircraft.iyy_slug_ft2 is None:
        raise InputError(f"{aircraft.name} has no mass.iyy_slug_ft2: a JSBSim model needs the pitch inertia")
    if pitch == "model" and aircraft.pitch is None:
        raise InputError(f"{aircraft.name} has no [pitch] data: use the attitude hold (pitch='hold')")
    if pitch == "hold" and effector is not None:
        raise InputError("the attitude hold (pitch='hold') has no effector: write the effector law with "
                         "pitch='model'")
    iyy = aircraft.iyy_slug_ft2
    # JSBSim's mass is emptywt / 32.174049; sim's is W / 32.174. Writing W * 32.174049 / 32.174 makes the two
    # masses equal, and the flat planet's g (32.174) then makes the weight force exactly W.
    emptywt = aircraft.weight_lb * JSBSIM_SLUG_LB / G0_FT_S2
    ae = aircraft.thrust_angle_rad
    span = aircraft.wing_area_ft2 / aircraft.mean_chord_ft  # only for JSBSim's lateral bookkeeping (none here)
    delta_var = effector_property(effector)
    # JSBSim evaluates these functions in this order: Q and the effector before C_m, C_L before C_D
    functions = _effector_functions(effector, aircraft) + _lift_drag_functions(aircraft.aero)
    if pitch == "model":
        functions.append(_pitch_function(aircraft, delta_var))
        pitch_axis = (" <function name=\"aero/coefficient/skijump-Cm\">\n   <description>pitching moment about the "
                      "CG</description>\n   <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft"
                      "</property><property>metrics/cbarw-ft</property><property>aero/function/skijump-cm</property>"
                      "</product>\n  </function>")
    else:
        w, z = HOLD_OMEGA_RAD_S, HOLD_ZETA
        pitch_axis = (" <function name=\"aero/coefficient/skijump-hold\">\n   <description>exact attitude hold: "
                      "I (w^2 (psi_cmd - psi) - 2 z w q)</description>\n   <sum>\n"
                      f"    <product><value>{_num(iyy * w * w)}</value><property>{PSI_CMD_PROPERTY}</property>"
                      "</product>\n"
                      f"    <product><value>{_num(-iyy * w * w)}</value><property>attitude/theta-rad</property>"
                      "</product>\n"
                      f"    <product><value>{_num(-2.0 * iyy * z * w)}</value><property>velocities/q-rad_sec"
                      "</property></product>\n   </sum>\n  </function>")
    origin = "<x> 0 </x> <y> 0 </y> <z> 0 </z>"
    source = aircraft.path if aircraft.path is not None else "(built in memory)"
    return f"""<?xml version="1.0"?>
<!-- Written by skijump (validation/jsbsim/model.py) from {source}: do not edit, it is rewritten. -->
<fdm_config name="{model_name(aircraft, pitch)}" version="2.0" release="BETA">
 <fileheader>
  <author>skijump</author>
  <description>{aircraft.name} as the skijump time-domain simulator flies it (pitch: {pitch})</description>
 </fileheader>
 <metrics>
  <wingarea unit="FT2"> {_num(aircraft.wing_area_ft2)} </wingarea>
  <wingspan unit="FT"> {_num(span)} </wingspan>
  <chord unit="FT"> {_num(aircraft.mean_chord_ft)} </chord>
  <location name="AERORP" unit="IN"> {origin} </location>
  <location name="EYEPOINT" unit="IN"> {origin} </location>
  <location name="VRP" unit="IN"> {origin} </location>
 </metrics>
 <mass_balance>
  <ixx unit="SLUG*FT2"> {_num(iyy)} </ixx>
  <iyy unit="SLUG*FT2"> {_num(iyy)} </iyy>
  <izz unit="SLUG*FT2"> {_num(iyy)} </izz>
  <emptywt unit="LBS"> {_num(emptywt)} </emptywt>
  <location name="CG" unit="IN"> {origin} </location>
 </mass_balance>
 <ground_reactions/>
 <external_reactions>
  <force name="thrust" frame="BODY">
   <location unit="IN"> {origin} </location>
   <direction> <x> {_num(math.cos(ae))} </x> <y> 0 </y> <z> {_num(-math.sin(ae))} </z> </direction>
  </force>
 </external_reactions>
 <flight_control name="skijump">
  <property value="0">{DELTA_PROPERTY}</property>
  <property value="0">{PSI_CMD_PROPERTY}</property>
 </flight_control>
 <aerodynamics>
{chr(10).join(functions)}
  <axis name="LIFT">
   <function name="aero/coefficient/skijump-CL">
    <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/function/skijump-cl</property></product>
   </function>
  </axis>
  <axis name="DRAG">
   <function name="aero/coefficient/skijump-CD">
    <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/function/skijump-cd</property></product>
   </function>
  </axis>
  <axis name="PITCH">
  {pitch_axis}
  </axis>
 </aerodynamics>
</fdm_config>
"""
