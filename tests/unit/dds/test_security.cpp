// rotamag/dds/security.h: which profiles turn DDS-Security on, the identity a service uses, and the six file
// properties it adds (or the error naming what is missing). Files only: no CA needed (the integration tests in
// tests/integration/security_test.cpp make real ones).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/security.h"

namespace rotamag::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

class SecurityFilesTest : public testing::DdsTest {
 protected:
  void SetUp() override {
    testing::DdsTest::SetUp();
    ::unsetenv("ROTAMAG_SECURITY_DIR");
    ::unsetenv("ROTAMAG_SECURITY_IDENTITY");
    ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(profilesFile()),
              ReturnCode_t::RETCODE_OK);
    dir_ = fs::temp_directory_path() / ("rotamag_security_unit_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    for (const char* f : {"ca/identity_ca.pem", "ca/permissions_ca.pem", "governance.p7s",
                          "identities/coil-drive/cert.pem", "identities/coil-drive/key.pem",
                          "identities/coil-drive/permissions.p7s"}) {
      fs::create_directories((dir_ / f).parent_path());
      std::ofstream(dir_ / f) << "x";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  static fdds::DomainParticipantQos profile(const std::string& name) {
    fdds::DomainParticipantQos q;
    EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(name, q),
              ReturnCode_t::RETCODE_OK);
    return q;
  }
  static std::map<std::string, std::string> properties(const fdds::DomainParticipantQos& q) {
    std::map<std::string, std::string> out;
    for (const auto& p : q.properties().properties()) out[p.name()] = p.value();
    return out;
  }
  fs::path dir_;
};

TEST_F(SecurityFilesTest, OnlyTheSecureProfileTurnsItOn) {
  EXPECT_FALSE(securityEnabled(profile("rotamag.participant")));
  EXPECT_FALSE(securityEnabled(profile("rotamag.participant.lab")));
  EXPECT_FALSE(securityEnabled(profile("rotamag.participant.discovery_client")));
  const auto p = properties(profile("rotamag.participant.secure"));
  EXPECT_EQ(p.at("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(p.at("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(p.at("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
}

TEST_F(SecurityFilesTest, IdentityIsTheServiceNameUnlessSet) {
  EXPECT_EQ(securityIdentity("coil-drive"), "coil-drive");
  ::setenv("ROTAMAG_SECURITY_IDENTITY", "field-planner-standby", 1);
  EXPECT_EQ(securityIdentity("field-planner"), "field-planner-standby");
}

TEST_F(SecurityFilesTest, AddsTheSixFilesOfTheIdentity) {
  ::setenv("ROTAMAG_SECURITY_DIR", dir_.c_str(), 1);
  auto q = profile("rotamag.participant.secure");
  const std::size_t before = q.properties().properties().size();
  addSecurityFiles(q, "coil-drive");
  const auto p = properties(q);
  const std::string d = "file://" + dir_.string();
  EXPECT_EQ(p.at("dds.sec.auth.builtin.PKI-DH.identity_ca"), d + "/ca/identity_ca.pem");
  EXPECT_EQ(p.at("dds.sec.auth.builtin.PKI-DH.identity_certificate"), d + "/identities/coil-drive/cert.pem");
  EXPECT_EQ(p.at("dds.sec.auth.builtin.PKI-DH.private_key"), d + "/identities/coil-drive/key.pem");
  EXPECT_EQ(p.at("dds.sec.access.builtin.Access-Permissions.permissions_ca"), d + "/ca/permissions_ca.pem");
  EXPECT_EQ(p.at("dds.sec.access.builtin.Access-Permissions.governance"), d + "/governance.p7s");
  EXPECT_EQ(p.at("dds.sec.access.builtin.Access-Permissions.permissions"),
            d + "/identities/coil-drive/permissions.p7s");
  EXPECT_EQ(q.properties().properties().size(), before + 6);
}

TEST_F(SecurityFilesTest, AFileTheProfileNamesIsKept) {
  ::setenv("ROTAMAG_SECURITY_DIR", dir_.c_str(), 1);
  auto q = profile("rotamag.participant.secure");
  q.properties().properties().emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", "file:///etc/lab/ca.pem");
  const std::size_t before = q.properties().properties().size();
  addSecurityFiles(q, "coil-drive");
  EXPECT_EQ(properties(q).at("dds.sec.auth.builtin.PKI-DH.identity_ca"), "file:///etc/lab/ca.pem");
  EXPECT_EQ(q.properties().properties().size(), before + 5);
}

TEST_F(SecurityFilesTest, MissingFolderOrFileIsAClearErrorAndAddsNothing) {
  auto q = profile("rotamag.participant.secure");
  try {
    addSecurityFiles(q, "coil-drive");
    ADD_FAILURE() << "no error without ROTAMAG_SECURITY_DIR";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ROTAMAG_SECURITY_DIR"), std::string::npos) << e.what();
  }
  ::setenv("ROTAMAG_SECURITY_DIR", dir_.c_str(), 1);
  auto q2 = profile("rotamag.participant.secure");
  try {
    addSecurityFiles(q2, "plant-sim");  // not enrolled
    ADD_FAILURE() << "no error for an identity that is not enrolled";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("identities/plant-sim/cert.pem"), std::string::npos) << what;
    EXPECT_NE(what.find("make_lab_ca.sh enrol"), std::string::npos) << what;
  }
  EXPECT_EQ(properties(q2), properties(profile("rotamag.participant.secure"))) << "an error added properties";
  // The last file missing: still nothing added.
  fs::remove(dir_ / "identities/coil-drive/permissions.p7s");
  auto q3 = profile("rotamag.participant.secure");
  EXPECT_THROW(addSecurityFiles(q3, "coil-drive"), std::runtime_error);
  EXPECT_EQ(properties(q3), properties(profile("rotamag.participant.secure"))) << "an error added properties";
}

}  // namespace
}  // namespace rotamag::dds
