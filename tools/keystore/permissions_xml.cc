#include "tools/keystore/permissions_xml.h"

#include <tinyxml2.h>

#include <stdexcept>

#include "tools/keystore/governance_xml.h"

namespace neurodmc::keystore {

namespace {

// XML's five special characters escaped (a subject may hold '&' or '<').
std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Criteria(const char* element, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string text = std::string("        <") + element + ">\n          <topics>\n";
  for (const std::string& topic : topics) {
    text += "            <topic>" + Escaped(topic) + "</topic>\n";
  }
  return text + "          </topics>\n        </" + element + ">\n";
}

std::string TextOf(const tinyxml2::XMLElement* element, const char* child) {
  const tinyxml2::XMLElement* found = element->FirstChildElement(child);
  if (found == nullptr) throw std::runtime_error(std::string("no <") + child + ">");
  const char* text = found->GetText();
  return text != nullptr ? text : "";
}

void AddTopics(const tinyxml2::XMLElement* rule, const char* kind, std::vector<std::string>* out) {
  for (auto* criteria = rule->FirstChildElement(kind); criteria != nullptr;
       criteria = criteria->NextSiblingElement(kind)) {
    for (auto* topics = criteria->FirstChildElement("topics"); topics != nullptr;
         topics = topics->NextSiblingElement("topics")) {
      for (auto* topic = topics->FirstChildElement("topic"); topic != nullptr;
           topic = topic->NextSiblingElement("topic")) {
        out->emplace_back(topic->GetText() != nullptr ? topic->GetText() : "");
      }
    }
  }
}

}  // namespace

std::string PermissionsXml(const std::string& grant_name, const std::string& subject,
                           const Validity& validity, const Role& role) {
  std::string xml;
  const auto line = [&xml](const std::string& text) { xml += text + "\n"; };
  line(R"(<?xml version="1.0" encoding="utf-8"?>)");
  line(R"(<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance")");
  line(
      R"(     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">)");
  line("  <permissions>");
  line(std::string("    <!-- role ") + role.name +
       " (neurodmc-keystore): its topics by name; loops share them, keyed by loop_id -->");
  line("    <grant name=\"" + Escaped(grant_name) + "\">");
  line("      <subject_name>" + Escaped(subject) + "</subject_name>");
  line("      <validity>");
  line("        <!-- UTC -->");
  line("        <not_before>" + XmlDateTime(validity.not_before) + "</not_before>");
  line("        <not_after>" + XmlDateTime(validity.not_after) + "</not_after>");
  line("      </validity>");
  line("      <allow_rule>");
  line("        <domains>");
  line("          <id_range>");
  line("            <min>" + std::to_string(kFirstSecuredDomain) + "</min>");
  line("            <max>" + std::to_string(kLastSecuredDomain) + "</max>");
  line("          </id_range>");
  line("        </domains>");
  xml += Criteria("publish", role.publish) + Criteria("subscribe", role.subscribe);
  line("      </allow_rule>");
  line("      <default>DENY</default>");
  line("    </grant>");
  line("  </permissions>");
  line("</dds>");
  return xml;
}

PermissionsGrant ParsePermissions(const std::string& xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error(std::string("not well-formed XML: ") +
                             (document.ErrorStr() != nullptr ? document.ErrorStr() : "?"));
  }
  const tinyxml2::XMLElement* root = document.RootElement();
  if (root == nullptr || std::string(root->Name()) != "dds") throw std::runtime_error("no <dds>");
  const tinyxml2::XMLElement* permissions = root->FirstChildElement("permissions");
  if (permissions == nullptr) throw std::runtime_error("no <permissions>");
  const tinyxml2::XMLElement* grant = permissions->FirstChildElement("grant");
  if (grant == nullptr) throw std::runtime_error("no <grant>");
  PermissionsGrant result;
  for (auto* g = grant; g != nullptr; g = g->NextSiblingElement("grant")) ++result.grant_count;
  result.subject_name = TextOf(grant, "subject_name");
  const tinyxml2::XMLElement* validity = grant->FirstChildElement("validity");
  if (validity == nullptr) throw std::runtime_error("no <validity>");
  result.not_before = TextOf(validity, "not_before");
  result.not_after = TextOf(validity, "not_after");
  for (auto* rule = grant->FirstChildElement("allow_rule"); rule != nullptr;
       rule = rule->NextSiblingElement("allow_rule")) {
    AddTopics(rule, "publish", &result.publish);
    AddTopics(rule, "subscribe", &result.subscribe);
  }
  result.default_action = TextOf(grant, "default");
  return result;
}

}  // namespace neurodmc::keystore
