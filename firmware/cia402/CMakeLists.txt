# CiA 402 master (in progress).
