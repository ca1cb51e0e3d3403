# hvio::backend (DESIGN §1).
