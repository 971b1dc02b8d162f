// librocklab_codecs.so: OpenCV's image and video readers behind the table of dic/codecs.hpp.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "dic/codecs.hpp"

namespace {

bool Read(const std::string& name, cv::Mat& m, std::string& error) {
  try {
    m = cv::imread(name, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    error = e.err;
    return false;
  }
  return true;
}

bool ReadPages(const std::string& name, std::vector<cv::Mat>& pages) {
  try {
    return cv::imreadmulti(name, pages, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    return false;
  }
}

bool ReadVideo(const std::string& name, const std::function<void(const cv::Mat&)>& each) {
  cv::VideoCapture video(name);
  if (!video.isOpened()) return false;
  cv::Mat m;
  while (video.read(m)) each(m);
  return true;
}

const rocklab::dic::Codecs kTable{Read, ReadPages, ReadVideo};

}  // namespace

extern "C" [[gnu::visibility("default")]] const rocklab::dic::Codecs* rocklab_dic_codecs() {
  return &kTable;
}
