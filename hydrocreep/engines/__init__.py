"""The engines that solve the model in time: exact (piecewise closed form), numerical (the discrete pistons), and what their responses show."""
