"""Column indices of the structure-of-arrays particle state (arrays are shaped [field, particle]).

One place names every column so that the physics, both engines and the result writer agree.
"""

# state: s[field, i] — integrated quantities and particle constants
# WPL: plastic work done on the particle; QHELD: heat taken by a held (fixed-temperature)
# particle, kept so that the heat books balance; WVISC: the artificial viscosity's dissipation
# and WAS: the work the artificial stress did, the particle's half of each of its pairs'; WRET:
# the elastic energy the radial return removed beyond the plastic work σ_y Δε̄ (the discrete
# return's own dissipation, (3/2) G Δε̄² a step where perfectly plastic: it vanishes with dt) [J/m]
X, Y, VX, VY, RHO, SXX, SXY, SYY, SZZ, T, EPS, EPSDOT, M, WPL, QHELD, WVISC, WAS, WRET = range(18)
N_STATE = 18
N_INTEGRATED = 10  # X..T are advanced by the predictor-corrector; saved in s0 each step

# rates: d[field, i], time derivatives of the integrated columns X..T (same order), and the
# rates of WVISC and WAS [W/m] (booked by the corrector)
DX, DY, DVX, DVY, DRHO, DSXX, DSXY, DSYY, DSZZ, DT, DWVISC, DWAS = range(12)
N_RATES = 12

# auxiliary per-particle values computed before the neighbour loop: pressure, sound speed,
# artificial stress, nearest-neighbour distance, and the rows of the corrected kernel gradient
# (physics.mls_gradient; set only where gradient_correction is on): x row CXX, CXY (linear),
# CXA, CXB, CXC (quadratic), y row likewise
(P, C, RXX, RXY, RYY, MINDIST, CXX, CXY, CYX, CYY, CXA, CXB, CXC, CYA, CYB, CYC,
 TCOND, GAX, GAY, VOL, TXX, TXY, TYY) = range(23)
N_AUX = 23
# TCOND: the temperature a particle shows to heat conduction (its own T; a mirror ghost's from
# its mirror particle), set each step where the scene has mirror ghosts
# GAX, GAY: the acceleration the plate's pairs give a clamp's image ghost, which its partner
# takes over (physics.ghosts, image_reaction_i) [m/s²]
# VOL, TXX, TXY, TYY: the terms every pair reads of its neighbour, computed once per particle by
# the predictor: the volume m/ρ [m²/m] and the stress over density squared (S − p I)/ρ²
# [Pa m⁶/kg²]

# the sums of the CPU's pair loop, per chunk of a case's particles: acc[chunk, particle, sum]
# (engine.pair_sums): the velocity gradient, the acceleration, the XSPH velocity, ρc dT/dt, the
# viscous and artificial-stress power sums, and the smallest r² (physics.rates.pair_increments)
(SUM_LXX, SUM_LXY, SUM_LYX, SUM_LYY, SUM_AX, SUM_AY, SUM_XSX, SUM_XSY, SUM_HEAT, SUM_VISC,
 SUM_WAS, SUM_MIN_R2) = range(12)
N_SUMS = 12

# contact, per workpiece particle: normal and friction force on it [N/m] (the friction force is
# also the elastic–plastic history), and running sums kept per particle so that no step needs a
# reduction: impulse Σ f dt [N s/m], friction work Σ |f_t||v_t| dt and the heat sent to the tool
# [J/m]; the current penetration depth into the tool (≥ 0) [m], for the health check; the work
# the contact takes from the tool's motion, −Σ f·(v − v_tool) dt [J/m]: the friction's
# dissipation and what the penalty and friction springs hold, for the energy books
FNX, FNY, FTX, FTY, IMPX, IMPY, WFR, QTOOL, DEPTH, WCON = range(10)
N_CONTACT = 10

# integer columns: iv[field, i]; MIRROR: id of the particle a mirror ghost reflects (−1: none),
# or, for an IMAGE_PARTNER, the id of its image ghost
CASE, MAT, FLAGS, PID, CELL, STATUS, MIRROR = range(7)
N_INT = 7

# flag bits
FIXED_VELOCITY = 1
FIXED_TEMPERATURE = 2
TOOL = 4  # thermal-only particle moved rigidly with the tool
MIRROR_ODD = 8  # a ghost beyond a fixed-temperature face: T = 2 T_s − T_mirror (else T_mirror)
# a clamp's image ghost: held, without stress, moving as the odd image of its partner (MIRROR),
# a free particle flagged IMAGE_PARTNER whose MIRROR is the ghost
IMAGE_GHOST = 16
IMAGE_PARTNER = 32
# a workpiece particle kept at rest, as the fixed end is, while it lies further ahead of the
# tool's tip than the tool record's moving_ahead; it moves for good once the tool comes within it
RESTING = 64

# the tool, each case's friction law and the numerical constants are named records
# (physics.records)

# status codes (per particle; 0 = good)
RETURN_MAPPING_FAILED = 1

# material table: mat[m, field]
(MAT_RHO0, MAT_K, MAT_G, MAT_COND, MAT_CP, MAT_A, MAT_B, MAT_C, MAT_MJC, MAT_NJC,
 MAT_EPS0, MAT_TR, MAT_TM, MAT_CHI, MAT_PLASTIC, MAT_MECHANICAL) = range(16)
N_MAT = 16
