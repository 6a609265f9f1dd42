"""Parameter identification: the joint EKF, the paper's per-orifice EKF, and their report."""
