import sys

sys.path.insert(0, "/tmp/devfit")  # DEV ONLY: removed when the fit branch's estimator lands
