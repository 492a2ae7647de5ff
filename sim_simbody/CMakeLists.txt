# Filled by the sim work.
