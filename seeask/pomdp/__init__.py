"""Decision making (paper, Section IV-C): questions, belief updates, referring expressions, planner."""
