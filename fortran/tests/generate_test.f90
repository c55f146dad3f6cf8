! The generation wrappers of module tetmesh: a cube surface given with 1-based ids and tags,
! meshed by the seed's pipeline (and TetGen when built in) with a report and a progress
! callback; its boundary, tags and volume; a region point; tetmesh_generate_file on a
! tests/data surface with the file's default sizing; the WCN bound; errors through stat.
!
! Usage: generate_test DATA_DIR   (tests/data)
module generate_test_progress
  use, intrinsic :: iso_c_binding
  use tetmesh
  implicit none
  integer :: calls = 0
  logical :: cancel = .false.
contains
  function on_progress(info, user_data) bind(C) result(stop_now)
    type(tetmesh_progress), intent(in) :: info
    type(c_ptr), value :: user_data
    integer(c_int) :: stop_now
    calls = calls + 1
    if (info%fraction < 0 .or. info%fraction > 1) calls = -1000000
    stop_now = 0
    if (cancel) stop_now = 1
    if (c_associated(user_data)) continue
  end function on_progress
end module generate_test_progress

program generate_test
  use, intrinsic :: iso_c_binding
  use tetmesh
  use generate_test_progress
  implicit none

  type(tetmesh_mesh) :: mesh
  type(tetmesh_options) :: opts
  type(tetmesh_sizing) :: sizing
  type(tetmesh_generate_report) :: report
  real(c_double) :: xyz(3, 8), h(1), bound, centre(3, 1)
  real(c_double), allocatable :: vol(:), region(:)
  integer(c_int32_t) :: tri(3, 12), tags(12), btri(3, 12), btags(12), ref(1)
  integer(c_int64_t) :: nnodes, ntets, ntri, worst
  character(len=1024) :: data
  integer :: ierr, mesher, i, j, base

  if (command_argument_count() < 1) call fail("usage: generate_test DATA_DIR")
  call get_command_argument(1, data)
  xyz = reshape(real([0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0, 0, 2, 2, 0, 2, 2, 2, 2, 0, 2, 2], &
                     c_double), [3, 8])
  tri = reshape([1, 3, 2, 1, 4, 3, 5, 6, 7, 5, 7, 8, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 4, 8, &
                 3, 8, 7, 4, 1, 5, 4, 5, 8], [3, 12])
  tags = [1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6]

  do mesher = 0, 1
    call tetmesh_options_create(opts)
    call tetmesh_options_set_int(opts, "mesher", mesher)
    calls = 0
    call tetmesh_generate(mesh, 8_c_int64_t, xyz, 12_c_int64_t, tri, tags, options=opts, &
                          report=report, progress=on_progress, stat=ierr)
    call tetmesh_options_destroy(opts)
    if (mesher == 1 .and. ierr == TETMESH_ERROR_UNSUPPORTED) then
      print '(a)', "generate_test: TetGen not built in, skipped"
      exit
    end if
    if (ierr /= TETMESH_OK) call fail("tetmesh_generate: " // tetmesh_last_error())
    if (calls <= 0) call fail("the progress callback was not called with fractions in [0, 1]")
    call tetmesh_check(mesh)
    call tetmesh_get_index_base(mesh, base)
    if (base /= 1) call fail("the generated mesh is not in base 1")
    call tetmesh_get_sizes(mesh, nnodes, ntets)
    if (report%tets /= ntets .or. report%surface_triangles /= 12) call fail("report counts")
    call tetmesh_get_boundary_sizes(mesh, ntri)
    if (ntri /= 12) call fail("the boundary is not the 12 input triangles")
    call tetmesh_get_boundary(mesh, btri, btags)
    do i = 1, 12
      do j = 1, 12
        if (same_triangle(tri(:, i), btri(:, j))) exit
      end do
      if (j > 12) call fail("an input triangle is not on the boundary")
      if (btags(j) /= tags(i)) call fail("a boundary tag was not kept")
    end do
    allocate(vol(ntets))
    call tetmesh_tet_measure(mesh, TETMESH_MEASURE_VOLUME, vol)
    if (any(vol <= 0)) call fail("a tet with volume <= 0")
    if (abs(sum(vol) - 8) > 1e-10_c_double * 8) call fail("the volume is not the cube's")
    deallocate(vol)
    call tetmesh_destroy(mesh)
  end do

  ! A region point: every tet gets ref 9.
  call tetmesh_options_create(opts)
  centre(:, 1) = [1, 1, 1]
  ref = 9
  call tetmesh_options_set_regions(opts, 1_c_int64_t, centre, ref)
  call tetmesh_options_set_int(opts, "generate_optimize", 0)
  call tetmesh_generate(mesh, 8_c_int64_t, xyz, 12_c_int64_t, tri, options=opts)
  call tetmesh_get_sizes(mesh, nnodes, ntets)
  allocate(region(ntets))
  call tetmesh_tet_measure(mesh, TETMESH_MEASURE_REGION, region)
  if (any(region /= 9)) call fail("the region point did not set ref 9")
  deallocate(region)  ! main-program allocatables are not freed at the end (LeakSanitizer)
  call tetmesh_destroy(mesh)
  call tetmesh_options_set_holes(opts, -1_c_int64_t, centre, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("set_holes(n = -1) accepted")
  call tetmesh_options_destroy(opts)

  ! Cancelled by the callback, and an open surface: errors through stat, no mesh.
  cancel = .true.
  call tetmesh_generate(mesh, 8_c_int64_t, xyz, 12_c_int64_t, tri, progress=on_progress, stat=ierr)
  if (ierr /= TETMESH_CANCELLED) call fail("cancel by the callback not reported")
  cancel = .false.
  call tetmesh_generate(mesh, 8_c_int64_t, xyz, 11_c_int64_t, tri, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_MESH) call fail("an open surface was not refused")
  if (index(tetmesh_last_error(), "triangle") == 0) call fail("message names no triangle")

  ! A surface file of tests/data with its own default sizing, meshed by TetGen (built in).
  call tetmesh_sizing_create_surface_file(sizing, trim(data) // &
                                          "/surfaces/S00_netgen_part1/netgen_part1.off")
  call tetmesh_sizing_evaluate(sizing, 1_c_int64_t, centre, h)
  if (h(1) <= 0) call fail("the surface field is not positive")
  call tetmesh_options_create(opts)
  call tetmesh_options_set_int(opts, "mesher", 1)
  call tetmesh_generate_file(mesh, trim(data) // "/surfaces/S00_netgen_part1/netgen_part1.off", &
                             sizing=sizing, options=opts, report=report, stat=ierr)
  call tetmesh_options_destroy(opts)
  if (ierr == TETMESH_OK) then
    call tetmesh_check(mesh)
    call tetmesh_get_index_base(mesh, base)
    if (base /= 1) call fail("the mesh of a file is not in base 1")
    call tetmesh_get_boundary_sizes(mesh, ntri)
    if (ntri /= report%surface_triangles) call fail("file: boundary is not the surface")
    call tetmesh_destroy(mesh)
  else if (ierr /= TETMESH_ERROR_UNSUPPORTED) then
    call fail("tetmesh_generate_file: " // tetmesh_last_error())
  end if
  call tetmesh_sizing_destroy(sizing)
  call tetmesh_generate_file(mesh, trim(data) // "/no_such.off", stat=ierr)
  if (ierr /= TETMESH_ERROR_IO) call fail("a missing file was not an i/o error")

  ! The WCN bound of the cube: right isosceles triangles, above 1.
  call tetmesh_surface_wcn_bound(8_c_int64_t, xyz, 12_c_int64_t, tri, bound, worst)
  if (bound <= 1.01_c_double .or. bound >= 2 .or. worst < 1 .or. worst > 12) &
    call fail("the cube's WCN bound")

  print '(a)', "generate_test: ok"

contains

  logical function same_triangle(a, b)
    integer(c_int32_t), intent(in) :: a(3), b(3)
    same_triangle = all([(any(b == a(i)), i = 1, 3)])
  end function same_triangle

  subroutine fail(message)
    character(len=*), intent(in) :: message
    write (*, '(a)') "generate_test: FAIL: " // message
    error stop 1
  end subroutine fail

end program generate_test
