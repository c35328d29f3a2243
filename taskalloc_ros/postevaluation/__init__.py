"""Section 7 of the paper: post-evaluation tests of evolved runs, Table 1 and Figures 3-7.

Pure Python over the batch engine (no rclpy): `selection` picks the groups each test evaluates,
`pipeline` runs the tests of a run (or of every run of a study) into `<run>/postevaluation/`,
`report` turns a post-evaluated study into Table 1, the Wilcoxon tests, Figures 3-7 and
report.md; `paper` holds the paper's published numbers that the report shows beside ours.
"""
