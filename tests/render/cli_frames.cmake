# The command line's frames path, end to end: `run --frames` and `compare --frames`
# write floor(duration x fps) + 1 PNGs of the requested size, `--video` an mp4 whose
# frame count and size ffprobe reads (skipped without ffmpeg/ffprobe), the ghost layout
# with forces and a skid threshold writes its frames, a bad render:
# key exits 2 with a --set message and writes nothing, and the frames after both
# runs of a comparison have stopped are held (nothing moves any more).
# Run as: cmake -DTL=... -DSRC=... -DWORK=... -P cli_frames.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(PAPER "${SRC}/scenarios/paper/elhadri-braking.yaml")
set(SHORT --set sim.duration=0.5 --set "expect={}" --set "render={fps: 20, width: 320, height: 180}")  # no bounds: they describe the 4 s run
set(N_SHORT 11)  # floor(0.5 x 20) + 1

function(tl_run name code)  # ARGN: the command line after the executable
  execute_process(COMMAND "${TL}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
  if(NOT rc EQUAL code)
    message(SEND_ERROR "${name}: exit ${rc}, expected ${code}\nstdout: ${so}\nstderr: ${se}")
  endif()
  set(out "${so}${se}" PARENT_SCOPE)
endfunction()

# Width and height of a PNG from its IHDR chunk (bytes 16..23, big-endian).
function(png_size file out_var)
  file(READ "${file}" hex OFFSET 0 LIMIT 24 HEX)
  string(SUBSTRING "${hex}" 0 16 sig)
  if(NOT sig STREQUAL "89504e470d0a1a0a")
    set(${out_var} "not a PNG" PARENT_SCOPE)
    return()
  endif()
  string(SUBSTRING "${hex}" 32 8 w)
  string(SUBSTRING "${hex}" 40 8 h)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  set(${out_var} "${w}x${h}" PARENT_SCOPE)
endfunction()

function(expect_frames name dir count size)
  file(GLOB frames "${dir}/frame_*.png")
  list(LENGTH frames n)
  if(NOT n EQUAL count)
    message(SEND_ERROR "${name}: ${n} frames in ${dir}, expected ${count}")
  endif()
  math(EXPR last "${count} - 1")
  foreach(k RANGE ${last})
    string(LENGTH "${k}" len)
    math(EXPR zeros "6 - ${len}")
    string(REPEAT "0" ${zeros} pad)
    set(f "${dir}/frame_${pad}${k}.png")
    if(NOT EXISTS "${f}")
      message(SEND_ERROR "${name}: ${f} missing")
      continue()
    endif()
    png_size("${f}" s)
    if(NOT s STREQUAL size)
      message(SEND_ERROR "${name}: ${f} is ${s}, expected ${size}")
    endif()
  endforeach()
endfunction()

# run --frames: exactly floor(duration x fps) + 1 frames of the requested size.
tl_run(run_frames 0 run "${PAPER}" --out "${WORK}/run" --frames "${WORK}/run/frames" --quiet ${SHORT})
expect_frames(run_frames "${WORK}/run/frames" ${N_SHORT} 320x180)

# compare --frames: the same count, both runs in every frame.
tl_run(compare_frames 0 compare "${PAPER}" --out "${WORK}/compare" --frames "${WORK}/compare/frames" --quiet --no-plots ${SHORT})
expect_frames(compare_frames "${WORK}/compare/frames" ${N_SHORT} 320x180)

# The keys of issue 14: both runs in one view, force arrows, another skid threshold.
tl_run(compare_ghost 0 compare "${PAPER}" --out "${WORK}/ghost" --frames "${WORK}/ghost/frames" --quiet --no-plots
       --set sim.duration=0.5 --set "expect={}"
       --set "render={fps: 20, width: 320, height: 180, layout: ghost, forces: true, skid_threshold: 0.5, camera: top}")
expect_frames(compare_ghost "${WORK}/ghost/frames" ${N_SHORT} 320x180)

# --video: ffprobe reads the frame count and the size.
find_program(FFMPEG ffmpeg)
find_program(FFPROBE ffprobe)
if(FFMPEG AND FFPROBE)
  tl_run(video 0 run "${PAPER}" --out "${WORK}/video" --video "${WORK}/video/run.mp4" --quiet ${SHORT})
  execute_process(COMMAND "${FFPROBE}" -v error -count_frames -select_streams v:0
                          -show_entries stream=codec_name,width,height,nb_read_frames -of csv=p=0 "${WORK}/video/run.mp4"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE probe ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT probe STREQUAL "h264,320,180,${N_SHORT}")
    message(SEND_ERROR "video: ffprobe says '${probe}' (exit ${rc}: ${err}), expected h264,320,180,${N_SHORT}")
  endif()
else()
  message(STATUS "cli_frames: ffmpeg/ffprobe not found, the --video part is skipped")
endif()

# A bad render: key exits 2 naming the --set and writes nothing.
tl_run(bad_camera 2 run "${PAPER}" --out "${WORK}/bad" --frames "${WORK}/bad/frames" --set "render={camera: drone}")
if(NOT out MATCHES "--set render=\\{camera: drone\\}:.*camera")
  message(SEND_ERROR "bad_camera: the message does not name the --set and the key: ${out}")
endif()
tl_run(bad_key 2 compare "${PAPER}" --out "${WORK}/bad2" --frames "${WORK}/bad2/frames" --set "render={fsp: 20}")
if(NOT out MATCHES "--set render=\\{fsp: 20\\}:.*unknown key 'fsp'")
  message(SEND_ERROR "bad_key: the message does not name the --set and the key: ${out}")
endif()
tl_run(bad_layout 2 compare "${PAPER}" --out "${WORK}/bad3" --frames "${WORK}/bad3/frames" --set "render={layout: mosaic}")
if(NOT out MATCHES "--set render=\\{layout: mosaic\\}:.*layout")
  message(SEND_ERROR "bad_layout: the message does not name the --set and the key: ${out}")
endif()
foreach(d bad bad2 bad3)
  if(EXISTS "${WORK}/${d}")
    message(SEND_ERROR "${d}: bad input must write nothing, but ${WORK}/${d} exists")
  endif()
endforeach()

# After both runs have stopped the frames are held: both cars stay where they came
# to rest (the side camera follows each car, so each view still shows its car), and
# two late frames are identical pixel for pixel (same renderer, deterministic PNG).
tl_run(held 0 compare "${PAPER}" --out "${WORK}/held" --frames "${WORK}/held/frames" --quiet --no-plots
       --set sim.duration=6 --set "controller.active=[1.1, 6]" --set "render={fps: 10, width: 320, height: 180}")
expect_frames(held "${WORK}/held/frames" 61 320x180)
foreach(run on off)
  file(READ "${WORK}/held/${run}/summary.json" summary)
  if(NOT summary MATCHES "\"final_time_s\": [0-5]\\.")
    message(SEND_ERROR "held: the ${run} run did not stop before 6 s, so the test shows nothing:\n${summary}")
  endif()
endforeach()
file(SHA256 "${WORK}/held/frames/frame_000055.png" h55)
file(SHA256 "${WORK}/held/frames/frame_000060.png" h60)
file(SHA256 "${WORK}/held/frames/frame_000000.png" h0)
if(NOT h55 STREQUAL h60)
  message(SEND_ERROR "held: frames 55 and 60 (5.5 s and 6 s, both runs stopped) differ: a run is not held")
endif()
if(h0 STREQUAL h60)
  message(SEND_ERROR "held: the last frame equals the first: nothing was rendered moving")
endif()
