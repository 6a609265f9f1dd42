"""Gymnasium environments of the mount (single, batched) and the stable-baselines3 adapter."""
