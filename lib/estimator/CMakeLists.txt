# hvio::estimator (DESIGN §1).
