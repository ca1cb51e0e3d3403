# Tests of hvio::frontend.
