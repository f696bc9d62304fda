"""FERL for the KHR-3HV humanoid in Drake. Importing the package registers the Gymnasium ids
``drake_ferl/KHR3HV-Walk-v0`` and ``drake_ferl/KHR3HV-Stairs-v0``."""


def _register() -> None:
    import gymnasium

    for env_id, task in (("drake_ferl/KHR3HV-Walk-v0", "walk"),
                         ("drake_ferl/KHR3HV-Stairs-v0", "stairs")):
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="drake_ferl.env:KHR3HVEnv",
                               kwargs={"task": task})


_register()
