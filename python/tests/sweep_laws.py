"""A control law importable by a study's workers ("sweep_laws:retrieve"), for test_sweep."""


def retrieve(t, links):
    """The reel of scenarios/stss-3body-controlled-retrieval.yaml at a constant 1 cm/s in (within its servo's acceleration)."""
    return {"tether": {"reel_rate_m_s": -0.01}}
