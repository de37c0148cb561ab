"""A chain of n_links links (bodies and 1 km tethers alternating, as in the benchmarks), as the
YAML text of a scenario, for the viewer's checks (tests/viewer) and the figures' (python/tests/test_figures.py)."""


def chain_yaml(n_links: int, duration_s: float, output_interval_s: float,
               tether_m: float = 1000.0, ea_n: float = 20000.0, mass_kg: float = 100.0,
               modes: int = 1) -> str:
    """modes per direction; the first mode of each starts deflected, the others at 0."""
    lines = ["name: chain-%d" % n_links,
             "orbit: {altitude_km: 400, first_link: pinned}",
             "links:"]
    for k in range(n_links):
        if k % 2 == 0:
            lines += ["  - name: body%d" % (k // 2),
                      "    rigid: {mass_kg: %g, inertia_kgm2: [[20, 0, 0], [0, 30, 0], [0, 0, 40]]}" % mass_kg,
                      "    initial: {pitch_deg: %g, roll_deg: %g}" % (1.0 + 0.1 * (k % 7), 0.5)]
        else:
            lines += ["  - name: tether%d" % (k // 2),
                      "    tether:",
                      "      ea_n: %g" % ea_n,
                      "      density_kg_per_m: 0.005",
                      "      damping: 0.01",
                      "      modes: {longitudinal: %d, in_plane: %d, out_of_plane: %d}" % (modes, modes, modes),
                      "      length: {profile: constant, length_m: %g}" % tether_m,
                      "    initial: {pitch_deg: %g, roll_deg: 0.5, in_plane_m: [%g%s],"
                      " out_of_plane_m: [%g%s], longitudinal_m: equilibrium}"
                      % (2.0 + 0.3 * (k % 5), 5e-4 * tether_m * (1 + k % 3), ", 0" * (modes - 1),
                         -3e-4 * tether_m, ", 0" * (modes - 1))]
    lines += ["simulation:",
              "  duration_s: %g" % duration_s,
              "  output_interval_s: %g" % output_interval_s]
    return "\n".join(lines) + "\n"
