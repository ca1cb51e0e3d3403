# hvio::frontend (DESIGN §1).
