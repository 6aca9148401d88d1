"""Deep RL on PyTorch (the `deep` extra); torch is imported lazily by the modules that need it."""
