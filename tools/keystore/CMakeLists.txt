# neurodmc-keystore: the DDS Security keystore (a CA, a signed governance, and one enclave
# folder per process: key, certificate, signed permissions), on OpenSSL 3's C API. The
# library also checks an enclave, so that a process names a bad file before Fast DDS
# refuses its participant with a generic error. enclave_layout.h and enclave_check.h
# need no OpenSSL.
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(tinyxml2 REQUIRED)

add_library(neurodmc_keystore
  openssl_handles.cc
  text_file.cc
  validity.cc
  certificate.cc
  handshake_order.cc
  smime.cc
  roles.cc
  governance_xml.cc
  permissions_xml.cc
  keystore.cc
  enclave_check.cc
  throwaway_keystore.cc
)
neurodmc_expose_headers(neurodmc_keystore FOLDER tools/keystore)
target_link_libraries(neurodmc_keystore PUBLIC OpenSSL::Crypto PRIVATE neurodmc_topics tinyxml2::tinyxml2)

add_executable(neurodmc-keystore app/keystore_main.cc)
target_link_libraries(neurodmc-keystore PRIVATE neurodmc_keystore neurodmc_process)
