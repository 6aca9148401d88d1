"""tdlab: reinforcement learning from the Bellman equations to deep agents."""

__version__ = "0.1.0"
