# The config sections each stage reads: the one list both the Makefile (its stamps) and
# gouge-sweep (its instance hashes) use. A stage reruns when one of these sections changes.
SECTIONS_generate := sample
SECTIONS_compact  := sample material time plate_servo output compact post
SECTIONS_shear    := material time plate_servo output compact shear post
SECTIONS_inject   := material time plate_servo output compact fluid shear_stress_servo inject post
SECTIONS_post     := material post
