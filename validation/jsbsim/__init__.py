"""JSBSim as an independent integrator: models written from the aircraft files (``model``), sessions and
their files (``session``), the fly-out in JSBSim with sim's controller and monitor (``fly``), the comparison
with sim and the Q domain (``compare``), and the stock f16 against its own extracted data (``stock_f16``).

Import order is one way: model <- session <- fly <- stock_f16 <- compare.
"""
