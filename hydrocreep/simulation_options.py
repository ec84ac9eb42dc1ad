"""The choices of ``simulate``, in a module of their own so that the command line can offer
them without importing the engines."""

__all__ = ["MODELS", "CAVITATION_MODES"]

#: ``stick-slip`` (hybrid, static friction), ``linear`` (the closed form), ``piston`` (discrete pistons).
MODELS = ("stick-slip", "linear", "piston")
#: ``clamp``: the load pressure cannot fall below 0; ``ignore``: the paper's linear model as written.
CAVITATION_MODES = ("clamp", "ignore")
