# CMake generated Testfile for 
# Source directory: /work/main/src
# Build directory: /work/main/build2/src
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
subdirs("fwlink")
subdirs("render")
subdirs("batch")
subdirs("mpi")
