# The rocklab executable links no image or video codec library: OpenCV's imgcodecs and videoio
# (with FFmpeg, GDAL, GDCM, ... behind them) are loaded by the DIC when it first reads a sequence
# (dic/codecs.hpp). Linked, they cost every run 52 MB resident and 0.15 s of start-up.
execute_process(COMMAND readelf -d ${EXE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${EXE} failed: ${err}")
endif()
foreach(lib opencv_imgcodecs opencv_videoio avcodec gdal)
  if(out MATCHES "NEEDED[^\n]*lib${lib}")
    message(FATAL_ERROR "${EXE} links lib${lib}:\n${out}")
  endif()
endforeach()
if(NOT out MATCHES "NEEDED[^\n]*libopencv_core")
  message(FATAL_ERROR "no NEEDED entry read from ${EXE} (is this readelf's format?):\n${out}")
endif()
