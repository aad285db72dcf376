# Fails the configure step if Debian's libblas.so.3 resolves to the reference BLAS:
# LibTorch would then run every matrix product ~15x slower (install libopenblas0-pthread,
# which scripts/setup.sh does). The test nn/blas_test checks the library actually loaded.
set(_alternative "libblas.so.3-${CMAKE_LIBRARY_ARCHITECTURE}")
if(NOT CMAKE_LIBRARY_ARCHITECTURE)
  set(_alternative "libblas.so.3-x86_64-linux-gnu")
endif()
execute_process(COMMAND update-alternatives --query ${_alternative}
                OUTPUT_VARIABLE _blas_query RESULT_VARIABLE _blas_status ERROR_QUIET)
if(NOT _blas_status EQUAL 0)
  message(FATAL_ERROR "No BLAS alternative '${_alternative}' is installed: run scripts/setup.sh "
                      "(it installs libopenblas0-pthread).")
endif()
string(REGEX MATCH "\nValue: ([^\n]*)" _ "${_blas_query}")
set(GAMMARL_BLAS "${CMAKE_MATCH_1}")
if(GAMMARL_BLAS MATCHES "/blas/libblas\\.so")
  message(FATAL_ERROR "libblas.so.3 points to the reference BLAS (${GAMMARL_BLAS}): LibTorch would be "
                      "~15x slower. Install libopenblas0-pthread (scripts/setup.sh) or run "
                      "'update-alternatives --config ${_alternative}'.")
endif()
message(STATUS "BLAS: ${GAMMARL_BLAS}")
