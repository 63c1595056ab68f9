//! A robot and a plan, ticked over time: the one run loop of tripod.
