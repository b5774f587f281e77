#pragma once
// omniradar/RadarEcho (docs/data-formats.md#bag-layout) as a ROS 1 C++ message: the struct plus the
// message traits and serializer that roscpp_serialization and rosbag_storage look up, laid out
// like gencpp output of the thesis's RadarEcho.msg. Only the C++17 adapter units include this.

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace omniradar {

struct RadarEcho {
  std_msgs::Header header;
  std::string ric_config;
  std::uint8_t n_sweeps = 0;
  double t_sweep = 0.0;  // seconds
  std::vector<std::uint32_t> packed_echo;

  using Ptr = boost::shared_ptr<RadarEcho>;
  using ConstPtr = boost::shared_ptr<const RadarEcho>;
};

// The message text of RadarEcho.msg, as the thesis (section 4.3.2) gives it.
inline constexpr const char* kRadarEchoMsgText =
    "Header header\n"
    "string ric_config\n"
    "uint8 n_sweeps\n"
    "float64 t_sweep\n"
    "uint32[] packed_echo\n";

}  // namespace omniradar

namespace ros {
namespace message_traits {

template <>
struct IsMessage<omniradar::RadarEcho> : TrueType {};
template <>
struct IsMessage<const omniradar::RadarEcho> : TrueType {};
template <>
struct IsFixedSize<omniradar::RadarEcho> : FalseType {};
template <>
struct IsFixedSize<const omniradar::RadarEcho> : FalseType {};
template <>
struct HasHeader<omniradar::RadarEcho> : TrueType {};
template <>
struct HasHeader<const omniradar::RadarEcho> : TrueType {};

// MD5 of "<md5 of std_msgs/Header> header\nstring ric_config\nuint8 n_sweeps\nfloat64 t_sweep\n
// uint32[] packed_echo" (ROS's rule); the value in docs/data-formats.md.
template <>
struct MD5Sum<omniradar::RadarEcho> {
  static const char* value() { return "f452cab5a434d664e23178fbbb3e03ad"; }
  static const char* value(const omniradar::RadarEcho&) { return value(); }
  static const std::uint64_t static_value1 = 0xf452cab5a434d664ULL;
  static const std::uint64_t static_value2 = 0xe23178fbbb3e03adULL;
};

template <>
struct DataType<omniradar::RadarEcho> {
  static const char* value() { return "omniradar/RadarEcho"; }
  static const char* value(const omniradar::RadarEcho&) { return value(); }
};

// The full definition (message text, then the embedded std_msgs/Header's text from Debian's
// std_msgs), as gencpp concatenates it.
template <>
struct Definition<omniradar::RadarEcho> {
  static const char* value() {
    static const std::string text = std::string(omniradar::kRadarEchoMsgText) + "\n" + std::string(80, '=') +
                                    "\nMSG: std_msgs/Header\n" + Definition<std_msgs::Header>::value();
    return text.c_str();
  }
  static const char* value(const omniradar::RadarEcho&) { return value(); }
};

}  // namespace message_traits

namespace serialization {

template <>
struct Serializer<omniradar::RadarEcho> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.ric_config);
    stream.next(m.n_sweeps);
    stream.next(m.t_sweep);
    stream.next(m.packed_echo);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization
}  // namespace ros
