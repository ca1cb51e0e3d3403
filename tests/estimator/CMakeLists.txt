# Tests of hvio::estimator.
