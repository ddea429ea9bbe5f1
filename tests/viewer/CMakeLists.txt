# Viewer tests: (1) Catch2 unit tests of the window-free logic; (2) the headless mode under Xvfb,
# its screenshots checked by a small PNG checker.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(test_viewer test_viewer_logic.cpp test_viewer_3d.cpp)
target_link_libraries(test_viewer PRIVATE evomesh_viewer_logic Catch2::Catch2WithMain)
target_compile_definitions(test_viewer PRIVATE EVOMESH_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
catch_discover_tests(test_viewer TEST_PREFIX "viewer: ")

add_executable(viewer_png_check png_check.cpp)
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(viewer_png_check PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(viewer_png_check PRIVATE ${STB_LIBRARY})

# A mesh file with element fields (region, x, centroid) for the screenshots of the Field colouring.
add_executable(viewer_write_element_fields write_element_fields.cpp)
target_link_libraries(viewer_write_element_fields PRIVATE evomesh_io)

find_program(XVFB_RUN xvfb-run)
if(NOT XVFB_RUN)
  message(STATUS "xvfb-run not found: the viewer's headless screenshot tests are skipped")
  return()
endif()

set(shots ${CMAKE_CURRENT_BINARY_DIR}/shots)
file(MAKE_DIRECTORY ${shots})
# viewer_shot(NAME SOURCE SCRIPT [OPTIONS...]): SOURCE is a demo name or a mesh file; OPTIONS go to
# the viewer (--clip, --orbit, ...)
function(viewer_shot name source script)
  if(EXISTS ${source})
    set(what ${source})
  else()
    set(what --demo ${source})
  endif()
  add_test(NAME "viewer: headless ${name}"
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:evomesh-viewer> ${what} --steps ${script}
            --screenshot ${shots}/${name}.png --window 1000x600 ${ARGN})
  set_tests_properties("viewer: headless ${name}" PROPERTIES FIXTURES_SETUP shot_${name} TIMEOUT 60)
endfunction()
function(viewer_check name)
  add_test(NAME "viewer: check ${name}" COMMAND viewer_png_check ${ARGN})
  set_tests_properties("viewer: check ${name}" PROPERTIES FIXTURES_REQUIRED "${fixtures}" TIMEOUT 20)
endfunction()

viewer_shot(duct_op disk-in-duct "stage,op")
viewer_shot(square_start ${PROJECT_SOURCE_DIR}/tests/data/io/medit_square.mesh "op*0")
viewer_shot(square_refined ${PROJECT_SOURCE_DIR}/tests/data/io/medit_square.mesh "cycle" --action refine --size 0.1)
viewer_shot(channel_step cylinder-channel "cycle,op")

set(fixtures shot_duct_op)
viewer_check(not_blank --distinct 50 ${shots}/duct_op.png)
viewer_check(highlight --magenta 20 ${shots}/duct_op.png)
set(fixtures shot_square_start shot_square_refined)
viewer_check(refinement --more-edges ${shots}/square_start.png ${shots}/square_refined.png)
set(fixtures shot_channel_step)
viewer_check(channel_not_blank --distinct 50 ${shots}/channel_step.png)
viewer_check(channel_highlight --magenta 20 ${shots}/channel_step.png)

# 3D (box3d and a tetrahedral file): the shaded surface and its edges, the clipping plane changes
# the image, the highlight appears after an operation and not before.
viewer_shot(box_start box3d "op*0")
viewer_shot(box_ops box3d "op*50")
viewer_shot(box_ops_clip box3d "op*50" --clip x:0.5)
viewer_shot(box_ops_clip_z box3d "op*50" --clip z:0.3 --orbit 120,30)
viewer_shot(box_refined box3d "stage")
# a tetrahedral file with no script at all: `evomesh-viewer FILE --screenshot OUT.png`
add_test(NAME "viewer: headless slab_file"
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:evomesh-viewer> ${PROJECT_SOURCE_DIR}/tests/data/viewer/slab_tets.mesh
          --screenshot ${shots}/slab_file.png --window 1000x600)
set_tests_properties("viewer: headless slab_file" PROPERTIES FIXTURES_SETUP shot_slab_file TIMEOUT 60)
set(fixtures shot_box_start)
viewer_check(box_not_blank --distinct 50 ${shots}/box_start.png)
viewer_check(box_shaded --shaded 20000 ${shots}/box_start.png)
viewer_check(box_edges --edges 1000 ${shots}/box_start.png)
viewer_check(box_no_highlight_before --no-magenta ${shots}/box_start.png)
set(fixtures shot_box_ops)
viewer_check(box_highlight --magenta 20 ${shots}/box_ops.png)
set(fixtures shot_box_ops shot_box_ops_clip shot_box_ops_clip_z)
viewer_check(box_clip_changes_image --differ 5000 ${shots}/box_ops.png ${shots}/box_ops_clip.png)
viewer_check(box_clip_moves --differ 5000 ${shots}/box_ops_clip.png ${shots}/box_ops_clip_z.png)
viewer_check(box_clip_shaded --shaded 20000 ${shots}/box_ops_clip.png)
viewer_check(box_clip_highlight --magenta 20 ${shots}/box_ops_clip.png)
set(fixtures shot_box_start shot_box_refined)
viewer_check(box_refinement --more-edges ${shots}/box_start.png ${shots}/box_refined.png)
set(fixtures shot_slab_file)
viewer_check(slab_file_shaded --shaded 20000 ${shots}/slab_file.png)
viewer_check(slab_file_edges --edges 500 ${shots}/slab_file.png)

# Bad arguments: exit 2 (no display needed); without a display: a clear error, non-zero.
add_test(NAME "viewer: bad --clip exit 2"
  COMMAND sh -c "\"$0\" --demo box3d --clip w:0.5 --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>)
add_test(NAME "viewer: bad --orbit exit 2"
  COMMAND sh -c "\"$0\" --demo box3d --orbit 10,95 --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>)
add_test(NAME "viewer: bad arguments exit 2"
  COMMAND sh -c "\"$0\" --steps 'jump*3' --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>)
add_test(NAME "viewer: no display" COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
         $<TARGET_FILE:evomesh-viewer> --demo disk-in-duct --steps op --screenshot ${shots}/none.png)
set_tests_properties("viewer: no display" PROPERTIES WILL_FAIL TRUE)

# The 3D dynamic cycle (sphere-in-box, H = 0.3): the image changes when the move stage has moved the
# sphere, the highlight appears after an operation, the task's own script runs.
viewer_shot(sphere_start sphere-in-box "op*0" --clip y:0.5 --orbit 55,20 --color sigma)
viewer_shot(sphere_moved sphere-in-box "stage" --clip y:0.5 --orbit 55,20 --color sigma)
viewer_shot(sphere_stages sphere-in-box "stage*3")
set(fixtures shot_sphere_start)
viewer_check(sphere_not_blank --distinct 50 ${shots}/sphere_start.png)
viewer_check(sphere_shaded --shaded 20000 ${shots}/sphere_start.png)
viewer_check(sphere_no_highlight_before --no-magenta ${shots}/sphere_start.png)
set(fixtures shot_sphere_start shot_sphere_moved)
viewer_check(sphere_move_changes_image --differ 5000 ${shots}/sphere_start.png ${shots}/sphere_moved.png)
viewer_check(sphere_highlight --magenta 20 ${shots}/sphere_moved.png)
set(fixtures shot_sphere_stages)
viewer_check(sphere_stages_not_blank --distinct 50 ${shots}/sphere_stages.png)
viewer_check(sphere_stages_highlight --magenta 20 ${shots}/sphere_stages.png)
add_test(NAME "viewer: bad --H exit 2"
  COMMAND sh -c "\"$0\" --demo sphere-in-box --H 0 --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>)
# The Field colouring by an element field. two_squares.msh with the element fields of
# viewer_write_element_fields: "region" (1 left, 2 right) colours the left square with the colour
# map's low end (viridis 0: 68,1,84) and the right one with its high end (253,231,37), each
# triangle flat; "x" (the centroid's) varies across the mesh. 3D: slab_tets.mesh cut and its
# surface coloured by x per tetrahedron.
add_test(NAME "viewer: element fields file 2d"
  COMMAND viewer_write_element_fields ${PROJECT_SOURCE_DIR}/tests/data/core2d/two_squares.msh ${shots}/two_squares_fields.vtu)
set_tests_properties("viewer: element fields file 2d" PROPERTIES FIXTURES_SETUP element_fields_2d TIMEOUT 20)
add_test(NAME "viewer: element fields file 3d"
  COMMAND viewer_write_element_fields ${PROJECT_SOURCE_DIR}/tests/data/viewer/slab_tets.mesh ${shots}/slab_fields.vtu)
set_tests_properties("viewer: element fields file 3d" PROPERTIES FIXTURES_SETUP element_fields_3d TIMEOUT 20)
# viewer_field_shot(NAME FILE FIXTURE [OPTIONS...]): a generated file, no steps
function(viewer_field_shot name file fixture)
  add_test(NAME "viewer: headless ${name}"
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:evomesh-viewer> ${file} --steps "op*0"
            --screenshot ${shots}/${name}.png --window 1000x600 ${ARGN})
  set_tests_properties("viewer: headless ${name}" PROPERTIES FIXTURES_REQUIRED ${fixture} FIXTURES_SETUP shot_${name} TIMEOUT 60)
endfunction()
viewer_field_shot(squares_region ${shots}/two_squares_fields.vtu element_fields_2d --field region)
viewer_field_shot(squares_x ${shots}/two_squares_fields.vtu element_fields_2d --field x)
viewer_field_shot(slab_x ${shots}/slab_fields.vtu element_fields_3d --field x --surface measure --clip y:0.5)
set(fixtures shot_squares_region)
viewer_check(element_field_low_end --near 68,1,84 20000 ${shots}/squares_region.png)
viewer_check(element_field_high_end --near 253,231,37 20000 ${shots}/squares_region.png)
set(fixtures shot_squares_region shot_squares_x)
viewer_check(element_field_x_differs --differ 20000 ${shots}/squares_region.png ${shots}/squares_x.png)
set(fixtures shot_slab_x)
viewer_check(element_field_3d_shaded --shaded 20000 ${shots}/slab_x.png)
add_test(NAME "viewer: unknown --field exit 2"
  COMMAND sh -c "\"$0\" \"$1\" --field pressure --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>
          ${PROJECT_SOURCE_DIR}/tests/data/io/medit_square.mesh)
add_test(NAME "viewer: --field with another --color exit 2"
  COMMAND sh -c "\"$0\" --demo cylinder-channel --color rho --field vorticity --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>)

add_test(NAME "viewer: bad --scheme exit 2"
  COMMAND sh -c "\"$0\" --demo sphere-in-box --scheme euler --screenshot x.png; test $? -eq 2" $<TARGET_FILE:evomesh-viewer>)

# Issue 26: a user's own mesh. The file opens as it is (view mode: --save without --steps writes the
# input unchanged, and needs no display), a move of its tag by the command's options, the regions
# and the tags coloured with a legend naming them (gmsh's physical names), the 3D default view
# through the sphere. The legend's swatches are in the right column's top corner: the box
# [W - 258, W - 8) x [0, 150); the region colours are category_color(0) (31,120,181) and (1)
# (255,128,13); the sphere's tag colour tag_color(4) (242,153,115), shaded.
set(data ${PROJECT_SOURCE_DIR}/tests/data)
viewer_shot(graded_view ${data}/core2d/graded.msh "op*0")
viewer_shot(graded_view_cycle ${data}/core2d/graded.msh "cycle*3")
viewer_shot(graded_move ${data}/core2d/graded.msh "cycle" --action move --tag body --rotate 30 --about 1.5,1 --cycles 2)
viewer_shot(graded_tags ${data}/core2d/graded.msh "op*0" --color tag)
viewer_shot(regions ${data}/core2d/two_regions.msh "op*0" --color region)
viewer_shot(volumes_regions ${data}/core3d/two_volumes.msh "op*0" --color region --clip y:0.5)
viewer_shot(sphere_default sphere-in-box "op*0")
viewer_shot(sphere_old_orbit sphere-in-box "op*0" --clip y:0.5 --orbit 35,25)
viewer_shot(volumes_move ${data}/core3d/two_volumes.msh "stage" --action move --tag interface --translate 0.25,0,0)
set(fixtures shot_graded_view)
viewer_check(graded_view_not_blank --distinct 50 ${shots}/graded_view.png)
viewer_check(graded_view_no_highlight --no-magenta ${shots}/graded_view.png)
set(fixtures shot_graded_view shot_graded_view_cycle)
# view mode: stepping changes nothing (the same image after three cycles)
add_test(NAME "viewer: check graded_view_unchanged" COMMAND sh -c "cmp \"$0\" \"$1\"" ${shots}/graded_view.png ${shots}/graded_view_cycle.png)
set_tests_properties("viewer: check graded_view_unchanged" PROPERTIES FIXTURES_REQUIRED "${fixtures}" TIMEOUT 20)
set(fixtures shot_graded_move shot_graded_view)
viewer_check(graded_move_not_blank --distinct 50 ${shots}/graded_move.png)
viewer_check(graded_move_changes_image --differ 5000 ${shots}/graded_view.png ${shots}/graded_move.png)
viewer_check(graded_move_highlight --magenta 20 ${shots}/graded_move.png)
set(fixtures shot_graded_tags)
viewer_check(graded_tags_legend --near-box -258,0,-8,150 31,120,181 100 ${shots}/graded_tags.png)
viewer_check(graded_tags_edges --near 214,39,41 300 ${shots}/graded_tags.png)
set(fixtures shot_regions)
viewer_check(regions_legend_first --near-box -258,0,-8,150 31,120,181 100 ${shots}/regions.png)
viewer_check(regions_legend_second --near-box -258,0,-8,150 255,128,13 100 ${shots}/regions.png)
viewer_check(regions_first_colour --near 31,120,181 5000 ${shots}/regions.png)
viewer_check(regions_second_colour --near 255,128,13 5000 ${shots}/regions.png)
set(fixtures shot_volumes_regions)
viewer_check(volumes_regions_shaded --shaded 20000 ${shots}/volumes_regions.png)
viewer_check(volumes_regions_first --hue 31,120,181 2000 ${shots}/volumes_regions.png 360,0,-266,-60)
viewer_check(volumes_regions_second --hue 255,128,13 200 ${shots}/volumes_regions.png 360,0,-266,-60)
viewer_check(volumes_regions_legend --near-box -258,0,-8,200 31,120,181 100 ${shots}/volumes_regions.png)
set(fixtures shot_sphere_default shot_sphere_old_orbit)
viewer_check(sphere_default_visible --hue 242,153,115 400 ${shots}/sphere_default.png 360,0,-266,-60)
viewer_check(sphere_default_legend --near-box -258,0,-8,150 242,153,115 100 ${shots}/sphere_default.png)
viewer_check(sphere_default_shaded --shaded 20000 ${shots}/sphere_default.png)
set(fixtures shot_volumes_move)
viewer_check(volumes_move_highlight --magenta 20 ${shots}/volumes_move.png)

# --save: headless without a display; the input as it is without --steps (saved twice: the same
# bytes), and the mesh after the script with it
add_test(NAME "viewer: --save as it is"
  COMMAND sh -c "env -u DISPLAY -u WAYLAND_DISPLAY \"$0\" \"$1\" --save \"$2/saved_a.msh\" && env -u DISPLAY \"$0\" \"$2/saved_a.msh\" --save \"$2/saved_b.msh\" && cmp \"$2/saved_a.msh\" \"$2/saved_b.msh\""
          $<TARGET_FILE:evomesh-viewer> ${data}/core2d/graded.msh ${shots})
add_test(NAME "viewer: --save after a move"
  COMMAND sh -c "env -u DISPLAY \"$0\" \"$1\" --action move --tag body --translate 0.5,0 --steps cycle --save \"$2/moved.vtu\" && test -s \"$2/moved.vtu\""
          $<TARGET_FILE:evomesh-viewer> ${data}/core2d/graded.msh ${shots})
# bad input: a clear message, a non-zero exit, never a crash
function(viewer_refuses name status)
  add_test(NAME "viewer: ${name} exit ${status}"
    COMMAND sh -c "\"$0\" \"$@\" --save x.msh; test $? -eq ${status}" $<TARGET_FILE:evomesh-viewer> ${ARGN})
endfunction()
viewer_refuses("unknown --action" 2 ${data}/core2d/graded.msh --action jump)
viewer_refuses("move without --tag" 2 ${data}/core2d/graded.msh --action move --translate 1,0)
viewer_refuses("a tag not in the mesh" 2 ${data}/core2d/graded.msh --action move --tag nozzle --translate 1,0)
viewer_refuses("an option without --action" 2 ${data}/core2d/graded.msh --tag body)
viewer_refuses("--size WxH" 2 ${data}/core2d/graded.msh --action refine --size 1000x600)
viewer_refuses("unreadable file" 1 /nonexistent/mesh.msh)
viewer_refuses("adapt without the field" 1 ${data}/core2d/graded.msh --action adapt --error pressure)
