! The wrappers of module tetmesh that legacy_solver_step does not reach: clone, index base,
! tet_measure, the options getters and enumeration, the ABI 0.2 capacities (a too-small array
! is refused, nothing is written), generate_tetgen, version constants. The mesh is a unit
! cube cut into 6 tets, built here, so the test needs no data file.
!
! Usage: wrappers_test WORK_DIR   (a writable folder for the surface file of generate_tetgen)
program wrappers_test
  use, intrinsic :: iso_c_binding
  use tetmesh
  use tetmesh_test_support, only: unit_cube
  implicit none

  type(tetmesh_mesh) :: mesh, copy, generated
  type(tetmesh_options) :: opts
  type(tetmesh_quality_stats) :: stats
  real(c_double) :: xyz(3, 8), xyz_back(3, 8), small_xyz(3, 7), value, lo, hi, def, max_cost
  real(c_double) :: volume(6), cost(6), short(5)
  integer(c_int32_t) :: tets(4, 6), tets_back(4, 6), refs(6), fixed(2), few(1)
  integer(c_int32_t), allocatable :: tris(:, :), tags(:)
  integer(c_int64_t) :: nnodes, ntets, ntri
  character(len=:), allocatable :: key, doc
  character(len=1024) :: work
  logical :: is_integer, found_cycles
  integer :: ierr, base, i

  if (command_argument_count() < 1) call fail("usage: wrappers_test WORK_DIR")
  call get_command_argument(1, work)
  call unit_cube(xyz, tets)

  ! ---- version constants (generated from project(VERSION)) agree with the library ----
  if (TETMESH_VERSION_NUMBER /= TETMESH_VERSION_MAJOR * 10000 + TETMESH_VERSION_MINOR * 100 + &
      TETMESH_VERSION_PATCH) call fail("TETMESH_VERSION_NUMBER is not major/minor/patch")
  if (tetmesh_version() /= TETMESH_VERSION_NUMBER) call fail("tetmesh_version() /= module's")
  if (.not. tetmesh_version_compatible()) call fail("library incompatible with the module")

  ! ---- create, clone, index base ----
  refs = 3  ! one region: different ones would make every interior face a region interface
  call tetmesh_create(mesh, 8_c_int64_t, xyz, 6_c_int64_t, tets, refs)
  call tetmesh_get_index_base(mesh, base)
  if (base /= 1) call fail("tetmesh_create did not give index base 1")
  call tetmesh_clone(mesh, copy)
  call tetmesh_get_index_base(copy, base)
  if (base /= 1) call fail("the clone lost the index base")
  call tetmesh_set_index_base(copy, 0)
  call tetmesh_get_index_base(copy, base)
  if (base /= 0) call fail("set_index_base(0) did not stick")
  call tetmesh_get_tets(copy, tets_back)
  if (any(tets_back /= tets - 1)) call fail("base-0 clone: tets are not the base-1 ones minus 1")
  call tetmesh_set_index_base(copy, 2, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("set_index_base(2) accepted")
  call tetmesh_destroy(copy)
  call tetmesh_get_sizes(mesh, nnodes, ntets)
  if (nnodes /= 8 .or. ntets /= 6) call fail("sizes of the cube")

  ! ---- arrays back with their capacity ----
  call tetmesh_get_nodes(mesh, xyz_back)
  if (any(xyz_back /= xyz)) call fail("get_nodes: coordinates differ")
  call tetmesh_get_tets(mesh, tets_back, refs)
  if (any(tets_back /= tets)) call fail("get_tets: tets differ")
  if (any(refs /= 3)) call fail("get_tets: refs differ")
  small_xyz = -7
  call tetmesh_get_nodes(mesh, small_xyz, stat=ierr)
  call expect_too_small(ierr, "get_nodes into 7 nodes")
  if (any(small_xyz /= -7)) call fail("a refused get_nodes wrote into the array")
  call tetmesh_get_tets(mesh, tets_back, refs(1:5), stat=ierr)  ! refs shorter than tets
  call expect_too_small(ierr, "get_tets with 5 refs")
  call tetmesh_get_boundary_sizes(mesh, ntri)
  if (ntri /= 12) call fail("the cube's hull is not 12 triangles")
  allocate(tris(3, ntri), tags(ntri))
  call tetmesh_get_boundary(mesh, tris, tags)
  if (any(tris < 1) .or. any(tris > 8)) call fail("boundary ids out of base-1 range")
  call tetmesh_get_boundary(mesh, tris(:, 1:11), stat=ierr)
  call expect_too_small(ierr, "get_boundary into 11 triangles")
  fixed = [1, 8]
  call tetmesh_set_fixed_nodes(mesh, 2_c_int64_t, fixed)
  few = -1
  call tetmesh_get_fixed_nodes(mesh, few, stat=ierr)
  call expect_too_small(ierr, "get_fixed_nodes into 1 node")
  if (few(1) /= -1) call fail("a refused get_fixed_nodes wrote into the array")

  ! ---- per-tet measures ----
  call tetmesh_tet_measure(mesh, TETMESH_MEASURE_VOLUME, volume)
  if (abs(sum(volume) - 1) > 1e-12_c_double) call fail("tet volumes do not sum to the cube's")
  if (any(volume <= 0)) call fail("a cube tet has no positive volume")
  call tetmesh_tet_measure(mesh, TETMESH_MEASURE_REGION, volume)
  if (any(volume /= 3)) call fail("MEASURE_REGION /= refs")
  call tetmesh_tet_measure(mesh, 99, volume, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("measure 99 accepted")
  call tetmesh_tet_measure(mesh, TETMESH_MEASURE_WCN, short, stat=ierr)
  call expect_too_small(ierr, "tet_measure into 5 values")
  call tetmesh_cost(mesh, max_cost, cost)
  if (maxval(cost) /= max_cost) call fail("per-tet costs disagree with the max cost")
  call tetmesh_cost(mesh, max_cost, short, stat=ierr)
  call expect_too_small(ierr, "cost into 5 values")
  call tetmesh_quality(mesh, stats)
  if (stats%tet_count /= 6 .or. stats%reoriented /= 0) call fail("quality of the cube")

  ! ---- options: values, bounds, enumeration ----
  call tetmesh_options_create(opts)
  call tetmesh_options_set_int(opts, "cycles", 7)
  call tetmesh_options_get_real(opts, "cycles", value)
  if (value /= 7) call fail("options_get_real(cycles) after set_int(7)")
  call tetmesh_options_get_real(opts, "no_such_key", value, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("options_get_real accepted an unknown key")
  call tetmesh_options_get_bounds("threshold", lo, hi, def)
  if (.not. (lo <= def .and. def <= hi)) call fail("threshold default outside its bounds")
  call tetmesh_options_get_bounds("beta", default_value=def)  ! outputs are optional
  if (tetmesh_options_count() < 1) call fail("no options")
  found_cycles = .false.
  do i = 1, tetmesh_options_count()
    call tetmesh_options_info(i, key, doc, is_integer)
    if (len(key) == 0 .or. len(doc) == 0) call fail("option without key or doc")
    if (key == "cycles") found_cycles = is_integer
  end do
  if (.not. found_cycles) call fail("options_info: no integer option 'cycles'")
  call tetmesh_options_info(tetmesh_options_count() + 1, key, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("options_info accepted count + 1")
  call tetmesh_options_destroy(opts)

  ! ---- TetGen from a surface file: the cube's hull ----
  call write_off(trim(work) // "/cube.off", xyz, tris)
  call tetmesh_generate_tetgen(generated, trim(work) // "/cube.off", "pq1.414Y", stat=ierr)
  if (ierr == TETMESH_OK) then
    call tetmesh_get_index_base(generated, base)
    if (base /= 1) call fail("generate_tetgen did not give index base 1")
    call tetmesh_check(generated)
    call tetmesh_destroy(generated)
    print '(a)', "generate_tetgen: ok"
  else if (ierr == TETMESH_ERROR_UNSUPPORTED) then
    print '(a)', "generate_tetgen: built without TetGen (unsupported, as documented)"
  else
    call fail("generate_tetgen: " // tetmesh_last_error())
  end if
  call tetmesh_generate_tetgen(generated, trim(work) // "/no_such.off", "pq", stat=ierr)
  if (ierr >= 0) call fail("generate_tetgen accepted a missing file")

  call tetmesh_destroy(mesh)
  ! Main-program allocatables live in MAIN__'s frame: free them, or LeakSanitizer reports them.
  deallocate(tris, tags, key)
  if (allocated(doc)) deallocate(doc)
  print '(a)', "wrappers_test: all checks passed"

contains

  subroutine write_off(path, xyz, tris)
    character(len=*), intent(in) :: path
    real(c_double), intent(in) :: xyz(:, :)
    integer(c_int32_t), intent(in) :: tris(:, :)
    integer :: unit, k

    open (newunit=unit, file=path, status="replace", action="write")
    write (unit, '(a)') "OFF"
    write (unit, '(i0,1x,i0,a)') size(xyz, 2), size(tris, 2), " 0"
    do k = 1, size(xyz, 2)
      write (unit, '(3(es24.16,1x))') xyz(:, k)
    end do
    do k = 1, size(tris, 2)
      write (unit, '(a,3(1x,i0))') "3", tris(:, k) - 1  ! OFF counts from 0
    end do
    close (unit)
  end subroutine write_off

  subroutine expect_too_small(ierr, what)
    integer, intent(in) :: ierr
    character(len=*), intent(in) :: what
    if (ierr /= TETMESH_ERROR_BUFFER_TOO_SMALL) then
      write (*, '(3a,i0,2a)') "wrappers_test: FAILED: ", what, ": stat ", ierr, ", ", &
          tetmesh_last_error()
      error stop 1
    end if
    if (index(tetmesh_last_error(), "too small") == 0) call fail(what // ": no 'too small' message")
  end subroutine expect_too_small

  subroutine fail(msg)
    character(len=*), intent(in) :: msg
    write (*, '(2a)') "wrappers_test: FAILED: ", msg
    error stop 1
  end subroutine fail

end program wrappers_test
