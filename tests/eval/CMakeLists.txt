# Tests of hvio::eval.
