"""A rimless wheel defined outside hopsim from its Lagrangian: docs/USER_MODELS.md."""
