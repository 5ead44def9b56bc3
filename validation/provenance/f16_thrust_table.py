"""The F-16's shipped thrust table (aircraft/data/f16_thrust.csv) from JSBSim's F100 engine model.

``python -m validation.provenance.f16_thrust_table`` loads JSBSim 1.3.3's stock f16 (its F100-PW-229
engine, engine/F100-PW-229.xml) at sea level, sets the throttle that gives the report's nominal thrust,
20,000 lb, at REFERENCE_KT, and reads the engine's thrust at that fixed throttle from 40 to 300 kt
(``stock_f16.thrust_table``: the state frozen, the engine run to its steady value at each speed). The
file holds thrust / 20,000 lb against true airspeed, so ``--thrust-model table`` flies the report's T/W at
the reference speed and the F100's fall of thrust with speed (ram drag) around it.
"""

from pathlib import Path

import numpy as np

from aircraft import kt_to_fps
from validation.jsbsim.stock_f16 import StockRig, StockSetup, thrust_table

REFERENCE_KT = 110.0
"""Where the table's ratio is 1: near the F-16's launch speeds (106 kt constant psi, 99 kt optimum alpha)."""
NOMINAL_THRUST_LB = 20_000.0  # report 3.1.2
SPEEDS_KT = np.arange(40.0, 301.0, 10.0)
TARGET = Path(__file__).resolve().parents[2] / "aircraft" / "data" / "f16_thrust.csv"


def main() -> None:
    rig = StockRig(StockSetup(tw=NOMINAL_THRUST_LB / 35_000.0, ramp_rad=0.2))
    throttle, _ = rig.throttle_for(kt_to_fps(REFERENCE_KT), NOMINAL_THRUST_LB)
    table = thrust_table(rig, throttle, REFERENCE_KT, SPEEDS_KT)
    lines = [
        "# F-16 thrust against true airspeed, sea level ISA, as a ratio of the report's nominal 20,000 lb (3.1.2).",
        "# Source: JSBSim 1.3.3 stock f16, engine F100-PW-229 (engine/F100-PW-229.xml), throttle held at "
        f"{throttle:.4f}, the setting that gives 20,000 lb at {REFERENCE_KT:g} kt; thrust read at each speed with the "
        "state frozen (validation/provenance/f16_thrust_table.py).",
        "airspeed_kt,thrust_ratio",
    ]
    lines += [f"{v:g},{r:.5f}" for v, r in zip(table.airspeed_kt, table.thrust_ratio, strict=True)]
    TARGET.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
