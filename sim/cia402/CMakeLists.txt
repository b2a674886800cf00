# Simulated CiA 402 drive (in progress).
