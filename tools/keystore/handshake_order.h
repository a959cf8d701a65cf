#pragma once

// Which participant starts a DDS Security handshake, and how the keystore makes a Cyclone
// DDS identity the one that does.
//
// Of two participants, the one with the lower GUID sends the handshake request. Both Fast
// DDS and Cyclone DDS take a secured participant's GUID prefix from SHA-256 of its
// certificate's subject (bit 0 set, then the digest's first 47 bits), so the order of two
// identities is fixed by their subjects. It matters between the two vendors: Fast DDS 2.9
// always requests DH+MODP-2048-256 and sends its public key as raw bytes, which Cyclone DDS
// 0.10 cannot read (it expects an ASN.1 INTEGER: "Failed to convert octet sequence to ASN1
// integer"); Cyclone requests ECDH+prime256v1, which Fast DDS answers. So a handshake
// between them completes only when the Cyclone participant requests. The keystore gives a
// Cyclone identity a subject whose digest starts with the byte 0, and every other identity
// one whose digest starts with 2 or more, so every Cyclone participant's GUID is lower than
// every Fast DDS participant's.

#include "tools/keystore/certificate.h"

namespace neurodmc::keystore {

/// The first byte of SHA-256 of @p subject's DER encoding (X509_NAME_digest), as a
/// certificate with that subject has it. @throws std::runtime_error.
unsigned char SubjectDigestFirstByte(const NameEntries& subject);

/// @p subject, with a dnQualifier added (counted up from 1) when needed, so that its digest
/// starts with 0 (@p requests_handshakes: a Cyclone DDS participant) or with 2 or more
/// (any other). About 256 tries for a Cyclone one, rarely any for the others.
NameEntries OrderedSubject(NameEntries subject, bool requests_handshakes);

}  // namespace neurodmc::keystore
