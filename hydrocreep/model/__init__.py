"""The machine and its physics: the quantities, their valid intervals, the SI design objects and the closed forms of Sec. II-IV."""
