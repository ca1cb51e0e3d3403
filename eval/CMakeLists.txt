# hvio::eval (DESIGN §1, §7).
