# hvio::init (DESIGN §1).
