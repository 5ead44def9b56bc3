"""The report's side of the evidence: its figures 1-33 redrawn from the solver (``figures``), the numbers
its text states against the solver (``report_numbers``), the time domain against the Q domain
(``time_domain``), and the cross-validation page that gathers everything with its checks (``page``)."""
