# SPDX-License-Identifier: GPL-3.0-or-later
"""Table 1 of Pieper et al. (2018) and the batch definitions of section 3.5."""

# Keys are the names used on the command line (-var material NAME).
TABLE1 = {
    "peppercorns": dict(mass_g=0.0272, density=551.47,
                        e_pp=0.627, e_pw_sorter=0.721, e_pw_belt=0.701,
                        mu_pp=0.4, mu_pw_sorter=0.326, mu_pw_belt=0.336,
                        mu_roll=0.00008, batch_g=50.0, dt=1e-5),
    "maize": dict(mass_g=0.2624, density=1212.12,
                  e_pp=0.705, e_pw_sorter=0.349, e_pw_belt=0.349,
                  mu_pp=0.2, mu_pw_sorter=0.352, mu_pw_belt=0.377,
                  mu_roll=0.00004, batch_g=200.0, dt=5e-6),
    "coffee": dict(mass_g=0.0915, density=1041.67,
                   e_pp=0.63, e_pw_sorter=0.492, e_pw_belt=0.492,
                   mu_pp=0.3, mu_pw_sorter=0.337, mu_pw_belt=0.357,
                   mu_roll=0.00004, batch_g=200.0, dt=2.5e-6),
}


def batch_mass_kg(variables):
    """The batch of a run's in.sorter variables: batch_mass, or the material's batch (50 g or
    200 g) when it is 0 or not set, as in.sorter reads it."""
    return float(variables.get("batch_mass", 0) or 0) or TABLE1[variables["material"]]["batch_g"] * 1e-3


# Time steps: the paper's 1e-5 s resolves each contact in about 7 steps (t_c = pi delta / v_c
# for the 0.5 % overlap at v_c). The explicit integration then loses restitution on strongly
# damped contacts (drop test, docs/cases.md: maize-steel 0.349 -> 0.267, coffee-steel
# 0.492 -> 0.429 at 1e-5 s). Each material uses the largest of 1e-5, 5e-6, 2.5e-6 s at
# which every pair of Table 1 comes out within 5 %.

# Atom types: the colour classes of the particles and the three wall materials.
TYPE_BLUE, TYPE_RED, TYPE_STEEL, TYPE_BELT, TYPE_HOOD = 1, 2, 3, 4, 5
N_TYPES = 5

# The hood over the separation container is lined with a damping mat (not in Table 1: the
# paper does not describe the hood). Bodies the jets throw at several m/s must come to rest
# in the reject compartment instead of bouncing back over the splitter, as in a real hood
# with rubber curtains: restitution 0.1, the steel's friction and the material's rolling
# friction, and the Young's modulus of soft rubber (1 to 10 MPa). Soft matters: a
# heavily damped contact as stiff as the particles' is not resolved at the scenes' steps
# when a clump strikes it off-centre (its rotation lowers the mass at the contact): at
# 16 m/s a quarter of the peppercorns struck it and came back faster than they arrived, 5
# of 20 thrown back out of the hood (docs/cases.md, "The hood's lining"; test
# cases_hood_impact). At 7 MPa the contact lasts long enough, and the outcome agrees with
# one at a ten times finer step. The drop test (in.drop, pair hood) checks the head-on
# restitution.
HOOD_RESTITUTION = 0.1
HOOD_YOUNGS_MODULUS = 7e6  # Pa

# Volume-based (= mass-based, one density per material) size distribution: five sizes,
# given as the ratio of each class's volume-equivalent diameter to the material's
# reference diameter, and the mass fraction of each class.
SIZE_RATIOS = (0.85, 0.925, 1.0, 1.075, 1.15)
SIZE_MASS_FRACTIONS = (0.10, 0.20, 0.40, 0.20, 0.10)

# Colour split, by mass; blue and red use the same templates, so it is also the
# expected split by number.
BLUE_FRACTION = 0.8
