# hvio::sim (DESIGN §1).
