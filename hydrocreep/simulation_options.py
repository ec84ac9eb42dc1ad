"""The choices of ``simulate``, in a module of their own so that the command line can offer
them without importing the engines."""

__all__ = ["MODELS", "CAVITATION_MODES"]

#: ``stick-slip`` (hybrid, static friction), ``linear`` (the closed form), ``piston`` (discrete pistons).
MODELS = ("stick-slip", "linear", "piston")
#: What the engines do where Eq. 10 would take the load pressure below tank pressure
#: (:mod:`hydrocreep.stick_slip`): ``cavity`` holds it at 0 until the void the load drew is
#: refilled (mass-conserving: a constant-flow load); ``clamp`` holds it only until the rotor
#: delivers the demand (a load that yields); ``ignore`` is the paper's linear model as written.
CAVITATION_MODES = ("cavity", "clamp", "ignore")
